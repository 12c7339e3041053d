#include "hotbed/coupling/gas_particle_coupling.hpp"

#include <algorithm>
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

GasParticleCoupling::GasParticleCoupling(const StaggeredGrid& grid, const CouplingProperties& props,
                                         std::size_t particles)
    : grid_(grid), props_(props), particle_volume_(kPi * props.diameter * props.diameter * props.diameter / 6.0) {
    const std::size_t cells = grid.cell_count();
    for (auto* a : {&solid_volume_, &solid_vx_, &solid_vy_, &beta_, &drag_vx_, &drag_vy_, &gamma_sum_, &gamma_vx_,
                    &gamma_vy_, &gas_ux_, &gas_uy_, &ergun_share_, &sauter_})
        a->assign(cells, 0.0);
    wen_yu_.assign(cells, WenYuCellFactors{});
    if (props.drag_law == DragLaw::beetstra) beetstra_.assign(cells, BeetstraCellFactors{});
    ergun_.assign(cells, 0);
    cell_force_.assign(cells, CellForce{});
    shares_.resize(particles);
    sums_ = ChunkedCellSums(particles, grid);
    coefficient_.resize(particles);
    chunk_totals_.resize((particles + ChunkedCellSums::kChunk - 1) / ChunkedCellSums::kChunk);
}

void GasParticleCoupling::resize_particles(std::size_t particles) {
    shares_.resize(particles);
    coefficient_.resize(particles);
    const std::size_t chunks = (particles + ChunkedCellSums::kChunk - 1) / ChunkedCellSums::kChunk;
    if (chunks != sums_.chunks()) sums_ = ChunkedCellSums(particles, grid_);
    chunk_totals_.resize(chunks);
}

void GasParticleCoupling::deposit(const Particles& p, GasFields& fields) {
    const bool equal = deposit_solids(p.x, p.y, p.vx, p.vy, p.radius, grid_, solid_volume_, solid_vx_, solid_vy_,
                                      shares_, sums_, props_.threads);
    equal_sizes_ = equal && (p.size() == 0 || p.radius[0] == 0.5 * props_.diameter);
    if (!equal_sizes_) {
        // d_32 = sum V / sum (V / d) per cell (gamma_vx_, gamma_vy_ are free until exchange_coefficients)
        deposit_volume_over_diameter(shares_, p.radius, grid_, sauter_, gamma_vx_, gamma_vy_, sums_, props_.threads);
        for (std::size_t c = 0; c < sauter_.size(); ++c)
            sauter_[c] = sauter_[c] > 0.0 ? solid_volume_[c] / sauter_[c] : props_.diameter;
    }
    voidage_from_solids(solid_volume_, grid_, fields.voidage, props_.min_voidage);
}

void GasParticleCoupling::add_exchanged_voidage(std::span<double> solid_change,
                                                std::span<double> voidage) const {
    const double inv_cell_volume = 1.0 / grid_.cell_volume(), lowest = props_.min_voidage;
    for (std::size_t c = 0; c < solid_change.size(); ++c) {
        if (solid_change[c] == 0.0) continue;
        const double s = solid_volume_[c];
        voidage[c] += voidage_of_solid(s + solid_change[c], inv_cell_volume, lowest) -
                      voidage_of_solid(s, inv_cell_volume, lowest);
        solid_change[c] = 0.0;
    }
}

// Per particle and share, in blocks: the branch-free part first (the coefficient 0), then the per-particle
// law's shares from a list (their sqrt and pow are the cost), each added to its chunk's cell arrays. Chunks
// of sums_ in parallel, added per cell in chunk order: the result does not depend on the number of threads.
template <class PerShare>
void GasParticleCoupling::share_coefficients(const Particles& p, PerShare per_share) {
    const std::size_t n = p.size();
    const double* slab_vz = p.dimension == 3 ? p.vz.data() : nullptr;
    const int nk = int((n + ChunkedCellSums::kChunk - 1) / ChunkedCellSums::kChunk);
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (int chunk = 0; chunk < nk; ++chunk) {
        const std::size_t chunk_begin = std::size_t(chunk) * ChunkedCellSums::kChunk;
        const std::size_t chunk_end = std::min(n, chunk_begin + ChunkedCellSums::kChunk);
        double* sums = sums_.chunk(std::size_t(chunk));  // the window of the deposit's prepare (same positions)
        const std::size_t first = sums_.first_cell(std::size_t(chunk));
        for (std::size_t start = chunk_begin; start < chunk_end; start += kBlock) {
            const std::size_t end = std::min(chunk_end, start + kBlock);
            int list[4 * kBlock];
            int count = 0;
            for (std::size_t l = start; l < end; ++l) {
                const CellShare& s = shares_[l];
                for (int k = 0; k < 4; ++k) {
                    coefficient_[l][k] = 0.0;
                    list[count] = int(4 * (l - start)) + k;
                    count += int(s.volume[k] > 0.0 && !ergun_[s.cell[k]]);
                }
            }
            for (int q = 0; q < count; ++q) {  // in particle and share order: the same sums as over all shares
                const std::size_t l = start + std::size_t(list[q] >> 2);
                const int k = list[q] & 3;
                const int c = shares_[l].cell[k];
                const double vx = p.vx[l], vy = p.vy[l];
                const double sx = gas_ux_[c] - vx, sy = gas_uy_[c] - vy;
                const double sz = slab_vz ? slab_vz[l] : 0.0;  // a slab's gas has no velocity through the depth
                const double slip = std::sqrt(sx * sx + sy * sy + sz * sz);
                const double wg = shares_[l].volume[k] * per_share(l, c, slip);  // the part inside the cell
                coefficient_[l][k] = wg;
                double* b = sums + 3 * (std::size_t(c) - first);
                b[0] += wg;
                b[1] += wg * vx;
                b[2] += wg * vy;
            }
        }
    }
}

void GasParticleCoupling::exchange_coefficients(const Particles& p, const GasFields& fields) {
    const double rho = props_.gas_density, mu = props_.gas_viscosity, d = props_.diameter;
    const double cell_volume = grid_.cell_volume();
    const double inv_vp = 1.0 / particle_volume_;
    const bool beetstra = props_.drag_law == DragLaw::beetstra;
    // Per cell: the gas velocity at the centre (Eqs. A.13-A.14), the law, and what the per-share work needs:
    //   Ergun (A.9, A.15): beta from the cell's slip and diameter (d_32 for mixed sizes); a share of volume
    //   V_k gets V_k * ergun_share_ (kg/s);
    //   Wen-Yu (A.10-A.12): the cell factors of the case's particle (drag.hpp, wen_yu_cell_factors), scaled
    //   per particle to its own diameter; the share's coefficient is V_k gamma_l / V_l;
    //   Beetstra: every cell per particle, the cell's part from eps and d_32.
    for (int j = 0; j < grid_.ny; ++j)
        for (int i = 0; i < grid_.nx; ++i) {
            const int c = grid_.cell(i, j);
            const CellVelocity u = cell_gas_velocity(fields, grid_, i, j);  // Eqs. (A.13)-(A.14)
            gas_ux_[c] = u.x;
            gas_uy_[c] = u.y;
            const double eps = fields.voidage[c];
            const bool ergun = !beetstra && uses_ergun(eps);
            ergun_[c] = ergun ? 1 : 0;
            if (ergun) {
                const double sx = u.x - solid_vx_[c], sy = u.y - solid_vy_[c];
                beta_[c] = ergun_beta(eps, std::sqrt(sx * sx + sy * sy), rho, mu, cell_diameter(c),
                                      props_.drag_law);  // (A.9), (A.15)
                drag_vx_[c] = solid_vx_[c];
                drag_vy_[c] = solid_vy_[c];
                ergun_share_[c] = solid_volume_[c] > 0 ? beta_[c] * cell_volume / solid_volume_[c] : 0.0;
                wen_yu_[c] = WenYuCellFactors{};
            } else {
                ergun_share_[c] = 0.0;
                if (beetstra)
                    beetstra_[c] = beetstra_cell_factors(eps, rho, mu, cell_diameter(c));
                else
                    wen_yu_[c] = wen_yu_cell_factors(eps, rho, mu, d, inv_vp, props_.drag_law);
            }
        }
    // gamma_l / V_l of a share of particle l in the per-particle cell c at slip |u - v_l|, one form per case
    // of the sizes and the law (chosen once, outside the loop):
    const WenYuCellFactors* wy = wen_yu_.data();
    const BeetstraCellFactors* bf = beetstra_.data();
    const double* radius = p.radius.data();
    const double vp = particle_volume_;
    auto wen_yu_equal = [wy](std::size_t, int c, double slip) { return wen_yu_coefficient_per_volume(wy[c], slip); };
    auto wen_yu_mixed = [wy, radius, d, vp](std::size_t l, int c, double slip) {
        const double r = radius[l];
        return wen_yu_coefficient_per_volume(wy[c], slip, wen_yu_size_scale(2.0 * r, sphere_volume_of_radius(r), d, vp));
    };
    auto beetstra_any = [bf, radius, mu, d, vp, equal = equal_sizes_](std::size_t l, int c, double slip) {
        const double r = radius[l];
        return equal ? beetstra_particle_coefficient(bf[c], slip, mu, d) / vp
                     : beetstra_particle_coefficient(bf[c], slip, mu, 2.0 * r) / sphere_volume_of_radius(r);
    };
    if (beetstra)
        share_coefficients(p, beetstra_any);
    else if (equal_sizes_)
        share_coefficients(p, wen_yu_equal);
    else
        share_coefficients(p, wen_yu_mixed);
    sums_.reduce(gamma_sum_.data(), gamma_vx_.data(), gamma_vy_.data(), props_.threads);
    const double inv_v = 1.0 / cell_volume;
    for (std::size_t c = 0; c < beta_.size(); ++c) {
        if (ergun_[c]) continue;
        beta_[c] = gamma_sum_[c] * inv_v;
        drag_vx_[c] = gamma_sum_[c] > 0 ? gamma_vx_[c] / gamma_sum_[c] : 0.0;
        drag_vy_[c] = gamma_sum_[c] > 0 ? gamma_vy_[c] / gamma_sum_[c] : 0.0;
    }
}

CouplingTotals GasParticleCoupling::particle_forces(Particles& p, const GasFields& fields) {
    const double rho = props_.gas_density;
    // Per cell, per unit share volume (N/m^3): the Ergun drag ergun_share (u - v_bar) (0 in Wen-Yu cells,
    // where the share's own coefficient multiplies u - v_l) and Eq. (A.16)'s f / eps.
    for (int j = 0; j < grid_.ny; ++j)
        for (int i = 0; i < grid_.nx; ++i) {
            const int c = grid_.cell(i, j);
            const CellVelocity u = cell_gas_velocity(fields, grid_, i, j);
            const double eps = fields.voidage[c];
            const double fx = beta_[c] * (u.x - drag_vx_[c]), fy = beta_[c] * (u.y - drag_vy_[c]);
            CellForce& f = cell_force_[c];
            f.ux = u.x;
            f.uy = u.y;
            f.drag_x = ergun_share_[c] * (u.x - solid_vx_[c]);
            f.drag_y = ergun_share_[c] * (u.y - solid_vy_[c]);
            f.press_x = fx / eps;
            f.press_y = fy / eps;
            f.ergun = ergun_share_[c];
        }
    const std::size_t n = p.size();
    const double buoyancy = particle_volume_ * rho * kGravity;  // V_p rho_g g of the case's particle
    const double rho_g = rho * kGravity;
    const double* radius = p.radius.data();
    const bool equal = equal_sizes_;
    const CellForce* cf = cell_force_.data();
    double* slab_fz = p.dimension == 3 ? p.gas_fz.data() : nullptr;
    // Per particle in fixed chunks, the totals (diagnostics) summed per chunk and the chunks in chunk order:
    // independent of the thread count.
    constexpr std::size_t chunk = ChunkedCellSums::kChunk;
    const int nk = int((n + chunk - 1) / chunk);
    const double* slab_vz = p.dimension == 3 ? p.vz.data() : nullptr;
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (int q = 0; q < nk; ++q) {
        const std::size_t begin = std::size_t(q) * chunk, end = std::min(n, begin + chunk);
        CouplingTotals t;
        for (std::size_t l = begin; l < end; ++l) {
            const CellShare& s = shares_[l];
            const double vx = p.vx[l], vy = p.vy[l];
            double drag_x = 0, drag_y = 0, press_x = 0, press_y = 0;
            for (int k = 0; k < 4; ++k) {  // empty shares: volume and coefficient 0
                const CellForce& f = cf[s.cell[k]];
                const double v = s.volume[k], coef = coefficient_[l][k];
                drag_x += v * f.drag_x + coef * (f.ux - vx);
                drag_y += v * f.drag_y + coef * (f.uy - vy);
                // Eq. (A.16): -V_p grad p = V_p (f / eps - rho_g g), f the cell's drag per unit volume
                press_x += v * f.press_x;
                press_y += v * f.press_y;
            }
            press_y += equal ? buoyancy : sphere_volume_of_radius(radius[l]) * rho_g;  // V_l rho_g g
            p.gas_fx[l] = drag_x + press_x;
            p.gas_fy[l] = drag_y + press_y;
            if (slab_fz) {  // a slab: the gas (one cell through the depth) resists the motion through the depth
                double resistance = 0.0;
                for (int k = 0; k < 4; ++k) resistance += s.volume[k] * cf[s.cell[k]].ergun + coefficient_[l][k];
                slab_fz[l] = -resistance * slab_vz[l];
            }
            t.drag_x += drag_x;
            t.drag_y += drag_y;
            t.pressure_x += press_x;
            t.pressure_y += press_y;
        }
        chunk_totals_[std::size_t(q)] = t;
    }
    CouplingTotals totals;
    for (int q = 0; q < nk; ++q) {
        const CouplingTotals& t = chunk_totals_[std::size_t(q)];
        totals.drag_x += t.drag_x;
        totals.drag_y += t.drag_y;
        totals.pressure_x += t.pressure_x;
        totals.pressure_y += t.pressure_y;
    }
    return totals;
}

}  // namespace hotbed
