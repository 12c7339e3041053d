#include "hotbed/dem/particles.hpp"

#include <algorithm>
#include <cstring>

namespace hotbed {

void Particles::resize(std::size_t n) {
    for (auto* a : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &gas_fx, &gas_fy, &temperature, &catalyst_mass, &polymer_mass})
        a->resize(n, 0.0);
    for (auto& w : wall_spring) w.resize(n, 0.0);
    id.resize(n);
    tracer.resize(n, 0);
    for (std::size_t i = 0; i < n; ++i) id[i] = std::int32_t(i);
}

namespace {
template <class T, class S>
void gather(std::vector<T>& a, std::span<const std::int32_t> order, std::span<S> scratch) {
    const std::size_t n = a.size();
    for (std::size_t k = 0; k < n; ++k) scratch[k] = S(a[order[k]]);
    for (std::size_t k = 0; k < n; ++k) a[k] = T(scratch[k]);
}
}  // namespace

void Particles::permute(std::span<const std::int32_t> order, std::span<double> scratch,
                        std::span<std::int32_t> scratch_int) {
    for (auto* a : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &gas_fx, &gas_fy, &temperature, &catalyst_mass, &polymer_mass})
        gather(*a, order, scratch);
    for (auto& w : wall_spring) gather(w, order, scratch);
    gather(id, order, scratch_int);
    gather(tracer, order, scratch_int);
}

}  // namespace hotbed
