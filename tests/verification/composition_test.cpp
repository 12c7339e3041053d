// Every model runs together with every other (issue 26, "everything composes"): each pair of the models below
// runs 0.05 s on a small reacting bed. For each pair: the case passes the physics checks, the gas mass and the
// energy balances close to 1e-9, the bed's mass balance closes to round-off (bed mass = placed + polymer made +
// fed - withdrawn), 1 and 2 threads give the same bits, and a run restarted from its state at 0.025 s gives the
// same bits as the straight run. The pairs that truly cannot run are listed in kRefused with their reason, and
// the test checks that the case checks refuse exactly those.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/setup/case_checks.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/simulation.hpp"
#include "support/composition_models.hpp"
#include "support/simulation_state.hpp"

namespace hotbed::test {
namespace {

bool same_law(const std::string& a, const std::string& b) {
    // the normal laws are one key: only one of them at a time
    const auto law = [](const std::string& n) { return n == "hertz" || n == "jkr"; };
    return law(a) && law(b);
}

// Pairs that cannot run, with the physical reason the checks give (a part of the message). Empty: every
// pair runs.
const std::vector<std::pair<std::string, std::string>> kRefused = {};

std::string refusal_of(const std::string& a, const std::string& b) {
    for (const auto& [pair, why] : kRefused)
        if (pair == a + "+" + b || pair == b + "+" + a) return why;
    return "";
}

struct PairCase {
    int a, b;
};

class Composition : public ::testing::TestWithParam<PairCase> {};

TEST_P(Composition, PairRunsWithClosedBalancesBitIdenticalOnThreadsAndRestart) {
    const Model &ma = models()[std::size_t(GetParam().a)], &mb = models()[std::size_t(GetParam().b)];
    Case c = composition_bed();
    ma.apply(c);
    mb.apply(c);
    c.name = std::string(ma.name) + "+" + mb.name;
    const std::string refused = refusal_of(ma.name, mb.name);
    if (!refused.empty()) {
        try {
            (void)Simulation::check_before_run(c);
            ADD_FAILURE() << c.name << " runs, but kRefused says it cannot (" << refused << ")";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(refused), std::string::npos) << e.what();
        }
        return;
    }
    ASSERT_NO_THROW((void)Simulation::check_before_run(c)) << c.name;

    expect_composed_run(c);
}

std::vector<PairCase> all_pairs() {
    std::vector<PairCase> pairs;
    const auto& m = models();
    for (int a = 0; a < int(m.size()); ++a)
        for (int b = a + 1; b < int(m.size()); ++b)
            if (!same_law(m[std::size_t(a)].name, m[std::size_t(b)].name)) pairs.push_back({a, b});
    return pairs;
}

INSTANTIATE_TEST_SUITE_P(EveryPair, Composition, ::testing::ValuesIn(all_pairs()),
                         [](const ::testing::TestParamInfo<PairCase>& info) {
                             return std::string(models()[std::size_t(info.param.a)].name) + "_" +
                                    models()[std::size_t(info.param.b)].name;
                         });

}  // namespace
}  // namespace hotbed::test
