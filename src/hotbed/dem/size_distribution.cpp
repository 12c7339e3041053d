#include "hotbed/dem/size_distribution.hpp"
#include "hotbed/dem/population.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string_view>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/random.hpp"

namespace hotbed {

namespace {

// A normal or lognormal in x = d (normal) or x = ln d (lognormal): mean and spread of x as given (by the
// basis), and the window in x.
struct Continuous {
    bool log_space = false;
    bool by_mass = false;
    double mean = 0.0, spread = 0.0;
    double x_low = 0.0, x_high = 0.0;
};

Continuous continuous_of(const ParticleSpec& p) {
    Continuous k;
    k.log_space = p.size_distribution == "lognormal";
    k.by_mass = p.fraction_basis == "mass";
    k.mean = k.log_space ? std::log(p.diameter) : p.diameter;
    k.spread = k.log_space ? std::log(p.diameter_gsd) : p.diameter_std;
    const SizeWindow w = size_window(p);
    k.x_low = k.log_space ? std::log(w.low) : w.low;
    k.x_high = k.log_space ? std::log(w.high) : w.high;
    return k;
}

// The number density of x, unnormalised: the given density, times (d_ref / d)^3 when it counts mass.
double number_density(const Continuous& k, double x) {
    const double z = (x - k.mean) / k.spread;
    const double g = std::exp(-0.5 * z * z);
    if (!k.by_mass) return g;
    return k.log_space ? g * std::exp(-3.0 * (x - k.mean)) : g * std::pow(k.mean / x, 3);
}

// Standard normal probability of (a, b), without cancellation in either tail.
double normal_probability(double a, double b) {
    if (a > 0.0) return 0.5 * (std::erfc(a / std::sqrt(2.0)) - std::erfc(b / std::sqrt(2.0)));
    return 0.5 * (std::erfc(-b / std::sqrt(2.0)) - std::erfc(-a / std::sqrt(2.0)));
}

// n draws by inverting the cumulative number distribution, tabulated by the trapezoidal rule on
// kTableIntervals intervals of the window (the density is taken as uniform within an interval).
std::vector<double> draw_continuous(const ParticleSpec& p, int n, Random& rng) {
    const Continuous k = continuous_of(p);
    const SizeWindow w = size_window(p);
    if (k.spread == 0.0) return std::vector<double>(std::size_t(n), std::clamp(p.diameter, w.low, w.high));
    const double h = (k.x_high - k.x_low) / kTableIntervals;
    std::vector<double> cumulative(kTableIntervals + 1, 0.0);
    double previous = number_density(k, k.x_low);
    for (int i = 1; i <= kTableIntervals; ++i) {
        const double f = number_density(k, i == kTableIntervals ? k.x_high : k.x_low + i * h);
        cumulative[i] = cumulative[i - 1] + 0.5 * (previous + f);
        previous = f;
    }
    const double total = cumulative.back();
    if (!(total > 0.0) || !std::isfinite(total))
        throw Error(
            fmt::format("particles.size_distribution = \"{}\": no particle sizes in the window [{}, {}] m",
                        p.size_distribution, w.low, w.high));
    std::vector<double> d(static_cast<std::size_t>(n));
    for (double& di : d) {
        const double t = rng.uniform() * total;
        const auto above = std::upper_bound(cumulative.begin(), cumulative.end(), t);
        const std::ptrdiff_t i =
            std::clamp<std::ptrdiff_t>(above - cumulative.begin() - 1, 0, kTableIntervals - 1);
        const double width = cumulative[i + 1] - cumulative[i];
        const double x = k.x_low + (double(i) + (width > 0.0 ? (t - cumulative[i]) / width : 0.5)) * h;
        di = std::clamp(k.log_space ? std::exp(x) : x, w.low, w.high);
    }
    return d;
}

// Fisher-Yates with our generator (std::shuffle's use of the generator is implementation-defined).
void shuffle(std::vector<double>& d, Random& rng) {
    for (std::size_t i = d.size(); i > 1; --i) {
        const std::size_t j = std::min(std::size_t(rng.uniform() * double(i)), i - 1);
        std::swap(d[i - 1], d[j]);
    }
}

std::vector<double> draw_discrete(const ParticleSpec& p, int n, Random& rng) {
    const std::vector<int> counts = largest_remainder_counts(discrete_number_fractions(p), n);
    std::vector<double> d;
    d.reserve(std::size_t(n));
    for (std::size_t i = 0; i < counts.size(); ++i) d.insert(d.end(), std::size_t(counts[i]), p.diameters[i]);
    shuffle(d, rng);
    return d;
}

std::vector<double> draw_from_file(const Case& c, Random& rng) {
    const ParticleSpec& p = c.particles;
    const std::vector<double> values = read_diameter_file(diameter_file_path(c));
    const bool by_mass = p.fraction_basis == "mass";
    if (!by_mass && values.size() == std::size_t(p.count)) return values;
    // Cumulative number weights: 1 each by number, 1/d^3 each by mass (every value an equal mass).
    std::vector<double> cumulative(values.size());
    double sum = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        sum += by_mass ? 1.0 / (values[i] * values[i] * values[i]) : 1.0;
        cumulative[i] = sum;
    }
    std::vector<double> d(static_cast<std::size_t>(p.count));
    for (double& di : d) {
        const auto at = std::upper_bound(cumulative.begin(), cumulative.end(), rng.uniform() * sum);
        di = values[std::min(std::size_t(at - cumulative.begin()), values.size() - 1)];
    }
    return d;
}

[[noreturn]] void fail_file(const std::string& path, std::size_t line, const std::string& what) {
    throw Error(fmt::format("{}:{}: {}", path, line, what));
}

}  // namespace

SizeWindow size_window(const ParticleSpec& p) {
    SizeWindow w{p.diameter, p.diameter};
    if (p.size_distribution == "normal") {
        w = {p.diameter - kNormalTail * p.diameter_std, p.diameter + kNormalTail * p.diameter_std};
    } else if (p.size_distribution == "lognormal") {
        // Hatch-Choate: the mass median is the number median times exp(3 ln^2 gsd).
        const double s = std::log(p.diameter_gsd), shift = std::exp(3.0 * s * s);
        const bool by_mass = p.fraction_basis == "mass";
        const double number_median = by_mass ? p.diameter / shift : p.diameter;
        const double mass_median = by_mass ? p.diameter : p.diameter * shift;
        w = {number_median * std::exp(-kLognormalTail * s), mass_median * std::exp(kLognormalTail * s)};
    } else {
        return w;
    }
    if (p.diameter_min) w.low = std::max(w.low, *p.diameter_min);
    if (p.diameter_max) w.high = std::min(w.high, *p.diameter_max);
    return w;
}

double window_probability(const ParticleSpec& p) {
    if (p.size_distribution != "normal" && p.size_distribution != "lognormal") return 1.0;
    const SizeWindow w = size_window(p);
    if (!(w.low <= w.high) || !(w.low > 0.0)) return 0.0;
    const Continuous k = continuous_of(p);
    if (k.spread == 0.0) return k.x_low <= k.mean && k.mean <= k.x_high ? 1.0 : 0.0;
    return normal_probability((k.x_low - k.mean) / k.spread, (k.x_high - k.mean) / k.spread);
}

std::vector<double> discrete_number_fractions(const ParticleSpec& p) {
    std::vector<double> f(p.fractions.begin(), p.fractions.end());
    if (p.fraction_basis == "mass") {
        for (std::size_t i = 0; i < f.size() && i < p.diameters.size(); ++i) {
            const double d = p.diameters[i];
            f[i] /= d * d * d;
        }
    }
    const double sum = std::accumulate(f.begin(), f.end(), 0.0);
    for (double& x : f) x /= sum;
    return f;
}

std::vector<int> largest_remainder_counts(std::span<const double> fractions, int n) {
    const double sum = std::accumulate(fractions.begin(), fractions.end(), 0.0);
    std::vector<int> counts(fractions.size());
    std::vector<double> remainder(fractions.size());
    long long given = 0;
    for (std::size_t i = 0; i < fractions.size(); ++i) {
        const double q = double(n) * fractions[i] / sum;
        counts[i] = int(std::floor(q));
        remainder[i] = q - counts[i];
        given += counts[i];
    }
    std::vector<std::size_t> order(fractions.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
    const long long left = std::clamp<long long>(n - given, 0, (long long)order.size());
    for (long long k = 0; k < left; ++k) ++counts[order[std::size_t(k)]];
    return counts;
}

std::vector<std::string> unused_size_keys(const ParticleSpec& p) {
    const std::string& kind = p.size_distribution;
    const bool continuous = kind == "normal" || kind == "lognormal";
    struct Use {
        const char* key;
        bool is_set;
        bool used;
    };
    const Use uses[] = {
        {"diameter_std", p.diameter_std != 0.0, kind == "normal"},
        {"diameter_gsd", p.diameter_gsd != 1.0, kind == "lognormal"},
        {"diameter_min", p.diameter_min.has_value(), continuous},
        {"diameter_max", p.diameter_max.has_value(), continuous},
        {"diameters", !p.diameters.empty(), kind == "discrete"},
        {"fractions", !p.fractions.empty(), kind == "discrete"},
        {"diameter_file", !p.diameter_file.empty(), kind == "file"},
        {"fraction_basis", p.fraction_basis != "number", kind != "mono"},
    };
    std::vector<std::string> unused;
    for (const Use& u : uses) {
        if (u.is_set && !u.used) unused.push_back(std::string("particles.") + u.key);
    }
    return unused;
}

std::vector<double> read_diameter_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open the diameter file", path));
    std::vector<double> values;
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        const std::string_view text = std::string_view(line).substr(0, line.find('#'));
        std::size_t at = 0;
        while (at < text.size()) {
            const std::size_t begin = text.find_first_not_of(", \t\r", at);
            if (begin == std::string_view::npos) break;
            const std::size_t end = std::min(text.find_first_of(", \t\r", begin), text.size());
            const std::string_view token = text.substr(begin, end - begin);
            double x = 0.0;
            const auto [rest, ec] = std::from_chars(token.data(), token.data() + token.size(), x);
            if (ec != std::errc{} || rest != token.data() + token.size())
                fail_file(path, number,
                          fmt::format("\"{}\" is not a number (the file holds diameters in m)", token));
            if (!std::isfinite(x) || !(x > 0.0))
                fail_file(path, number,
                          fmt::format("a diameter must be a finite number > 0 (m), got {}", token));
            values.push_back(x);
            at = end;
        }
    }
    if (in.bad()) throw Error(fmt::format("{}: cannot read the diameter file", path));
    if (values.empty()) throw Error(fmt::format("{}: the diameter file holds no diameters", path));
    return values;
}

std::string diameter_file_path(const Case& c) {
    const std::filesystem::path file(c.particles.diameter_file);
    if (file.is_absolute()) return file.string();
    return (std::filesystem::path(c.source).parent_path() / file).string();
}

// The population's sizes (dem/population.hpp), the last draw kept per thread: the case checks ask for the
// sizes many times (largest, smallest, the lattice, the summary) and a draw of a large bed takes milliseconds.
namespace {
constexpr int kMaxDrawnParticles = 10'000'000;

std::vector<double> population_diameters(const Case& c) {
    struct Last {
        PopulationLaw law;
        int count = -1;
        std::uint64_t seed = 0;
        std::vector<double> diameters;
    };
    thread_local Last last;
    const PopulationLaw law = population_law(c);
    const auto same = [](const PopulationLaw& a, const PopulationLaw& b) {
        return a.growth.catalyst_density == b.growth.catalyst_density &&
               a.growth.polymer_density == b.growth.polymer_density &&
               a.growth.deactivation_rate == b.growth.deactivation_rate && a.rate_factor == b.rate_factor &&
               a.grain_diameter == b.grain_diameter && a.grain_gsd == b.grain_gsd && a.cstr == b.cstr &&
               a.residence_time == b.residence_time && a.min_diameter == b.min_diameter;
    };
    if (last.count == c.particles.count && last.seed == c.random.seed && same(last.law, law)) return last.diameters;
    try {
        last.diameters = draw_population(law, c.particles.count, c.random.seed).diameter;
    } catch (const Error& e) {
        last.count = -1;
        const auto at = c.given.find("population.min_diameter");
        throw Error(fmt::format("{}: {}", at != c.given.end() ? at->second : c.source, e.what()));
    }
    last.law = law;
    last.count = c.particles.count;
    last.seed = c.random.seed;
    return last.diameters;
}
}  // namespace

std::vector<double> particle_diameters(const Case& c) {
    const ParticleSpec& p = c.particles;
    const int n = std::max(0, p.count);
    // A drawn bed is a sample in memory: refused beyond kMaxDrawnParticles before drawing (a count such as
    // 2^31 - 1 would take minutes and gigabytes before the lattice check could say that it does not fit).
    if (n > kMaxDrawnParticles && (p.size_distribution != "mono" || c.population.enabled)) {
        const auto at = c.given.find("particles.count");
        throw Error(fmt::format("{}: particles.count = {} with {} draws a size for every particle: at most {}",
                                at != c.given.end() ? at->second : c.source, n,
                                c.population.enabled ? std::string("[population]")
                                                     : "particles.size_distribution = \"" + p.size_distribution + "\"",
                                kMaxDrawnParticles));
    }
    if (c.population.enabled) return population_diameters(c);  // it wins
    if (p.size_distribution == "mono") return std::vector<double>(std::size_t(n), p.diameter);
    Random rng(c.random.seed ^ kSizeStream);
    if (p.size_distribution == "discrete") return draw_discrete(p, n, rng);
    if (p.size_distribution == "file") return draw_from_file(c, rng);
    if (p.size_distribution == "normal" || p.size_distribution == "lognormal")
        return draw_continuous(p, n, rng);
    throw Error(fmt::format("{}: unknown particles.size_distribution \"{}\"", c.source, p.size_distribution));
}

SizeSummary summarize_sizes(std::span<const double> diameters, double density) {
    SizeSummary s;
    s.count = diameters.size();
    if (diameters.empty()) return s;
    const auto [smallest, largest] = std::minmax_element(diameters.begin(), diameters.end());
    s.smallest = *smallest;
    s.largest = *largest;
    double sum = 0.0, squares = 0.0, cubes = 0.0;
    for (const double d : diameters) {
        sum += d;
        squares += d * d;
        cubes += d * d * d;
    }
    s.number_mean = sum / double(diameters.size());
    s.sauter_mean = cubes / squares;
    s.bed_mass = density * kPi * cubes / 6.0;
    return s;
}

SizeSummary size_summary(const Case& c) {
    const ParticleSpec& p = c.particles;
    if (p.size_distribution != "mono" || c.population.enabled)
        return summarize_sizes(particle_diameters(c), p.density);
    // Equal spheres without a sample (a case may hold more particles than are worth allocating to check it).
    SizeSummary s;
    s.count = std::size_t(std::max(0, p.count));
    s.smallest = s.largest = s.number_mean = s.sauter_mean = p.diameter;
    s.bed_mass = double(s.count) * particle_mass(c);
    return s;
}

double largest_diameter(const Case& c) {
    if (c.particles.size_distribution == "mono" && !c.population.enabled) return c.particles.diameter;
    const std::vector<double> d = particle_diameters(c);
    return d.empty() ? c.particles.diameter : *std::max_element(d.begin(), d.end());
}

double smallest_diameter(const Case& c) {
    // fed particles (feed.*) are in the bed too: the time step must resolve their collisions
    const double fed = c.feed.enabled ? c.feed.diameter : c.particles.diameter;
    if (c.particles.size_distribution == "mono" && !c.population.enabled) return std::min(c.particles.diameter, fed);
    const std::vector<double> d = particle_diameters(c);
    return std::min(fed, d.empty() ? c.particles.diameter : *std::min_element(d.begin(), d.end()));
}

}  // namespace hotbed
