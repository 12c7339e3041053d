#include "hotbed/dem/particles.hpp"

#include <algorithm>
#include <cstring>

#include <omp.h>

#include "hotbed/core/state_io.hpp"

namespace hotbed {

void Particles::resize(std::size_t n) {
    for (auto* a : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &gas_fx, &gas_fy, &temperature, &catalyst_mass, &polymer_mass})
        a->resize(n, 0.0);
    for (auto& w : wall_spring) w.resize(n, 0.0);
    id.resize(n);
    tracer.resize(n, 0);
    for (std::size_t i = 0; i < n; ++i) id[i] = std::int32_t(i);
}

void Particles::permute(std::span<const std::int32_t> order, std::span<std::vector<double>> spares,
                        std::vector<std::int32_t>& spare_int) {
    const std::size_t n = size();
    // Gather each array into a spare one and swap them: one pass per array, no copy back. The arrays are
    // shared among the threads, one spare each.
    std::vector<double>* arrays[] = {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &gas_fx, &gas_fy, &temperature,
                                     &catalyst_mass, &polymer_mass, &wall_spring[0], &wall_spring[1],
                                     &wall_spring[2], &wall_spring[3]};
    constexpr int kArrays = int(sizeof(arrays) / sizeof(arrays[0]));
    const int threads = int(spares.size());
#pragma omp parallel num_threads(threads)
    {
        const int me = omp_get_thread_num(), team = omp_get_num_threads();
        std::vector<double>& spare = spares[std::size_t(me)];
        spare.resize(n);
        for (int a = me; a < kArrays; a += team) {
            std::vector<double>& array = *arrays[a];
            for (std::size_t k = 0; k < n; ++k) spare[k] = array[order[k]];
            array.swap(spare);
        }
        if (me == team - 1) {
            spare_int.resize(n);
            for (std::size_t k = 0; k < n; ++k) spare_int[k] = id[order[k]];
            id.swap(spare_int);
            for (std::size_t k = 0; k < n; ++k) spare_int[k] = tracer[order[k]];
            for (std::size_t k = 0; k < n; ++k) tracer[k] = std::uint8_t(spare_int[k]);
        }
    }
}

void Particles::save_state(StateWriter& w) const {
    w.tag("PART");
    for (const auto* a : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &gas_fx, &gas_fy, &temperature, &catalyst_mass,
                          &polymer_mass})
        w.vec(*a);
    for (const auto& s : wall_spring) w.vec(s);
    w.vec(id);
    w.vec(tracer);
}

void Particles::load_state(StateReader& r, std::size_t expected_count) {
    r.expect_tag("PART");
    for (auto* a : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &gas_fx, &gas_fy, &temperature, &catalyst_mass,
                    &polymer_mass})
        r.vec_exact(*a, expected_count, "a particle array");
    for (auto& s : wall_spring) r.vec_exact(s, expected_count, "a wall spring array");
    r.vec_exact(id, expected_count, "the particle ids");
    r.vec_exact(tracer, expected_count, "the tracer flags");
    std::vector<std::uint8_t> seen(expected_count, 0);
    for (std::int32_t v : id) {
        if (v < 0 || std::size_t(v) >= expected_count || seen[v]) r.fail("particle ids are not a permutation");
        seen[v] = 1;
    }
}

}  // namespace hotbed
