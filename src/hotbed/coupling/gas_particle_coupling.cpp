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
                    &gamma_vy_, &gas_ux_, &gas_uy_, &ergun_share_, &wen_yu_re_, &wen_yu_a_, &wen_yu_b_})
        a->assign(cells, 0.0);
    ergun_.assign(cells, 0);
    cell_force_.assign(cells, CellForce{});
    shares_.resize(particles);
    sums_ = ChunkedCellSums(particles, grid);
    coefficient_.resize(particles);
    chunk_totals_.resize((particles + ChunkedCellSums::kChunk - 1) / ChunkedCellSums::kChunk);
}

void GasParticleCoupling::deposit(const Particles& p, GasFields& fields) {
    deposit_solids(p.x, p.y, p.vx, p.vy, 0.5 * props_.diameter, grid_, solid_volume_, solid_vx_, solid_vy_, shares_,
                   sums_, props_.threads);
    voidage_from_solids(solid_volume_, grid_, fields.voidage, props_.min_voidage);
}

void GasParticleCoupling::exchange_coefficients(const Particles& p, const GasFields& fields) {
    const double rho = props_.gas_density, mu = props_.gas_viscosity, d = props_.diameter;
    const double cell_volume = grid_.cell_volume();
    const double inv_vp = 1.0 / particle_volume_;
    const double law = props_.drag_law == DragLaw::paper ? 1.0 : 0.0;  // one more 1/eps (drag.hpp)
    // Per cell: the gas velocity at the centre (Eqs. A.13-A.14), the law, and what the per-share work needs:
    //   Ergun (A.9, A.15): beta from the cell's slip; a share of volume V_k gets V_k * ergun_share_ (kg/s);
    //   Wen-Yu (A.10-A.12): gamma per particle = wen_yu_a_ (1 + 0.15 Re^0.687) for Re = wen_yu_re_ |w| < 1000,
    //   else wen_yu_b_ |w|; the share's coefficient is V_k / V_p times that (wen_yu_particle_coefficient's
    //   formula with the cell's factors taken out of the per-particle loop).
    for (int j = 0; j < grid_.ny; ++j)
        for (int i = 0; i < grid_.nx; ++i) {
            const int c = grid_.cell(i, j);
            const CellVelocity u = cell_gas_velocity(fields, grid_, i, j);  // Eqs. (A.13)-(A.14)
            gas_ux_[c] = u.x;
            gas_uy_[c] = u.y;
            const double eps = fields.voidage[c];
            const bool ergun = uses_ergun(eps);
            ergun_[c] = ergun ? 1 : 0;
            if (ergun) {
                const double sx = u.x - solid_vx_[c], sy = u.y - solid_vy_[c];
                beta_[c] = ergun_beta(eps, std::sqrt(sx * sx + sy * sy), rho, mu, d,
                                      props_.drag_law);  // (A.9), (A.15)
                drag_vx_[c] = solid_vx_[c];
                drag_vy_[c] = solid_vy_[c];
                ergun_share_[c] = solid_volume_[c] > 0 ? beta_[c] * cell_volume / solid_volume_[c] : 0.0;
                wen_yu_re_[c] = wen_yu_a_[c] = wen_yu_b_[c] = 0.0;
            } else {
                const double voidage_factor =
                    (eps == 1.0 ? 1.0 : std::pow(eps, -1.65)) * (law > 0 ? 1.0 / eps : 1.0);
                ergun_share_[c] = 0.0;
                wen_yu_re_[c] = rho * eps * d / mu;
                wen_yu_a_[c] = 3.0 * kPi * mu * d / eps * voidage_factor * inv_vp;
                wen_yu_b_[c] = 0.125 * kPi * d * d * rho * 0.44 * voidage_factor * inv_vp;
            }
        }
    const std::size_t n = p.size();
    // Per particle and share, in blocks: the branch-free part first (the Wen-Yu coefficient 0), then the
    // Wen-Yu shares from a list (their sqrt and pow are the cost), each added to its chunk's cell arrays.
    // Chunks of sums_ in parallel, added per cell in chunk order: the result does not depend on the number
    // of threads.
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
            for (int q = 0; q < count;
                 ++q) {  // in particle and share order: the same sums as over all shares
                const std::size_t l = start + std::size_t(list[q] >> 2);
                const int k = list[q] & 3;
                const int c = shares_[l].cell[k];
                const double vx = p.vx[l], vy = p.vy[l];
                const double sx = gas_ux_[c] - vx, sy = gas_uy_[c] - vy;
                const double slip = std::sqrt(sx * sx + sy * sy);
                const double re = wen_yu_re_[c] * slip;
                const double gamma = re < kWenYuReynoldsLimit
                                         ? wen_yu_a_[c] * (1.0 + 0.15 * std::pow(re, 0.687))
                                         : wen_yu_b_[c] * slip;  // (A.10)-(A.12) / V_p
                const double wg = shares_[l].volume[k] * gamma;  // weighted by the part inside the cell
                coefficient_[l][k] = wg;
                double* b = sums + 3 * (std::size_t(c) - first);
                b[0] += wg;
                b[1] += wg * vx;
                b[2] += wg * vy;
            }
        }
    }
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
        }
    const std::size_t n = p.size();
    const double buoyancy = particle_volume_ * rho * kGravity;
    const CellForce* cf = cell_force_.data();
    // Per particle in fixed chunks, the totals (diagnostics) summed per chunk and the chunks in chunk order:
    // independent of the thread count.
    constexpr std::size_t chunk = ChunkedCellSums::kChunk;
    const int nk = int((n + chunk - 1) / chunk);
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
            press_y += buoyancy;
            p.gas_fx[l] = drag_x + press_x;
            p.gas_fy[l] = drag_y + press_y;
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
