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

void Particles::permute(std::span<const std::int32_t> order, Spares& spares, std::span<const std::int32_t> first) {
    const std::size_t n = size();
    std::vector<double>* arrays[] = {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &gas_fx, &gas_fy, &temperature,
                                     &catalyst_mass, &polymer_mass, &wall_spring[0], &wall_spring[1],
                                     &wall_spring[2], &wall_spring[3]};
    constexpr int kArrays = int(sizeof(arrays) / sizeof(arrays[0]));
    static_assert(kArrays == std::tuple_size_v<decltype(spares.real)>);
    for (auto& a : spares.real) a.resize(n);
    spares.id.resize(n);
    spares.tracer.resize(n);
    const int parts = int(first.size()) - 1;
    const std::int32_t* __restrict from = order.data();
#pragma omp parallel num_threads(parts)
    {
        const int me = omp_get_thread_num(), team = omp_get_num_threads();
        for (int part = me; part < parts; part += team) {
            const std::size_t k0 = std::size_t(first[std::size_t(part)]), k1 = std::size_t(first[std::size_t(part) + 1]);
            for (int a = 0; a < kArrays; ++a) {
                const double* __restrict src = arrays[a]->data();
                double* __restrict dst = spares.real[std::size_t(a)].data();
                for (std::size_t k = k0; k < k1; ++k) dst[k] = src[from[k]];
            }
            for (std::size_t k = k0; k < k1; ++k) {
                spares.id[k] = id[std::size_t(from[k])];
                spares.tracer[k] = tracer[std::size_t(from[k])];
            }
        }
    }
    for (int a = 0; a < kArrays; ++a) arrays[a]->swap(spares.real[std::size_t(a)]);
    id.swap(spares.id);
    tracer.swap(spares.tracer);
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
