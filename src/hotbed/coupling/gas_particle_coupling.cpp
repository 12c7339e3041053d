#include "hotbed/coupling/gas_particle_coupling.hpp"

#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

GasParticleCoupling::GasParticleCoupling(const StaggeredGrid& grid, const CouplingProperties& props,
                                         std::size_t particles)
    : grid_(grid), props_(props), particle_volume_(kPi * props.diameter * props.diameter * props.diameter / 6.0) {
    const std::size_t cells = grid.cell_count();
    for (auto* a : {&solid_volume_, &solid_vx_, &solid_vy_, &beta_, &drag_vx_, &drag_vy_, &gamma_sum_, &gamma_vx_,
                    &gamma_vy_, &gas_ux_, &gas_uy_})
        a->assign(cells, 0.0);
    ergun_.assign(cells, 0);
    shares_.resize(particles);
    coefficient_.resize(particles);
    drag_x_.assign(particles, 0.0);
    drag_y_.assign(particles, 0.0);
}

void GasParticleCoupling::deposit(const Particles& p, GasFields& fields) {
    deposit_solids(p.x, p.y, p.vx, p.vy, 0.5 * props_.diameter, grid_, solid_volume_, solid_vx_, solid_vy_, shares_);
    voidage_from_solids(solid_volume_, grid_, fields.voidage, props_.min_voidage);
}

void GasParticleCoupling::exchange_coefficients(const Particles& p, const GasFields& fields) {
    const double rho = props_.gas_density, mu = props_.gas_viscosity, d = props_.diameter;
    const double cell_volume = grid_.cell_volume();
    for (int j = 0; j < grid_.ny; ++j)
        for (int i = 0; i < grid_.nx; ++i) {
            const int c = grid_.cell(i, j);
            const CellVelocity u = cell_gas_velocity(fields, grid_, i, j);  // Eqs. (A.13)-(A.14)
            gas_ux_[c] = u.x;
            gas_uy_[c] = u.y;
            const double eps = fields.voidage[c];
            ergun_[c] = uses_ergun(eps) ? 1 : 0;
            if (ergun_[c]) {
                const double sx = u.x - solid_vx_[c], sy = u.y - solid_vy_[c];
                beta_[c] = ergun_beta(eps, std::sqrt(sx * sx + sy * sy), rho, mu, d, props_.drag_law);  // (A.9), (A.15)
                drag_vx_[c] = solid_vx_[c];
                drag_vy_[c] = solid_vy_[c];
            }
            gamma_sum_[c] = gamma_vx_[c] = gamma_vy_[c] = 0.0;
        }
    const std::size_t n = p.size();
    const double inv_vp = 1.0 / particle_volume_;
    // Per particle and share (parallel: the Wen-Yu law's powers are the cost), then the sums per cell in
    // particle order (serial, so the result does not depend on the number of threads).
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (std::size_t l = 0; l < n; ++l) {
        const CellShare& s = shares_[l];
        for (int k = 0; k < 4; ++k) {
            const int c = s.cell[k];
            if (s.volume[k] <= 0.0) {
                coefficient_[l][k] = 0.0;
            } else if (ergun_[c]) {
                // the cell's drag beta V (u - v_bar), shared by volume
                coefficient_[l][k] = solid_volume_[c] > 0 ? beta_[c] * cell_volume * s.volume[k] / solid_volume_[c] : 0.0;
            } else {
                const double sx = gas_ux_[c] - p.vx[l], sy = gas_uy_[c] - p.vy[l];
                const double gamma = wen_yu_particle_coefficient(fields.voidage[c], std::sqrt(sx * sx + sy * sy), rho,
                                                                 mu, d, props_.drag_law);  // (A.10)-(A.12)
                coefficient_[l][k] = s.volume[k] * inv_vp * gamma;  // weighted by the part inside the cell
            }
        }
    }
    for (std::size_t l = 0; l < n; ++l) {
        const CellShare& s = shares_[l];
        for (int k = 0; k < 4; ++k) {
            const int c = s.cell[k];
            if (s.volume[k] <= 0.0 || ergun_[c]) continue;
            const double wg = coefficient_[l][k];
            gamma_sum_[c] += wg;
            gamma_vx_[c] += wg * p.vx[l];
            gamma_vy_[c] += wg * p.vy[l];
        }
    }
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
    for (int j = 0; j < grid_.ny; ++j)
        for (int i = 0; i < grid_.nx; ++i) {
            const int c = grid_.cell(i, j);
            const CellVelocity u = cell_gas_velocity(fields, grid_, i, j);
            gas_ux_[c] = u.x;
            gas_uy_[c] = u.y;
        }
    CouplingTotals totals;
    const std::size_t n = p.size();
    const double buoyancy = particle_volume_ * rho * kGravity;
    double* drag_x_out = drag_x_.data();
    double* drag_y_out = drag_y_.data();
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (std::size_t l = 0; l < n; ++l) {
        const CellShare& s = shares_[l];
        double drag_x = 0, drag_y = 0, press_x = 0, press_y = buoyancy;
        for (int k = 0; k < 4; ++k) {
            const double coef = coefficient_[l][k];
            if (s.volume[k] <= 0.0) continue;
            const int c = s.cell[k];
            const double vref_x = ergun_[c] ? solid_vx_[c] : p.vx[l];
            const double vref_y = ergun_[c] ? solid_vy_[c] : p.vy[l];
            drag_x += coef * (gas_ux_[c] - vref_x);
            drag_y += coef * (gas_uy_[c] - vref_y);
            // Eq. (A.16): -V_p grad p = V_p (f / eps - rho_g g), f the cell's drag per unit volume
            const double eps = fields.voidage[c];
            const double fx = beta_[c] * (gas_ux_[c] - drag_vx_[c]);
            const double fy = beta_[c] * (gas_uy_[c] - drag_vy_[c]);
            press_x += s.volume[k] * fx / eps;
            press_y += s.volume[k] * fy / eps;
        }
        p.gas_fx[l] = drag_x + press_x;
        p.gas_fy[l] = drag_y + press_y;
        drag_x_out[l] = drag_x;
        drag_y_out[l] = drag_y;
    }
    // Totals in particle order (diagnostics; independent of the thread count).
    for (std::size_t l = 0; l < n; ++l) {
        totals.drag_x += drag_x_out[l];
        totals.drag_y += drag_y_out[l];
        totals.pressure_x += p.gas_fx[l] - drag_x_out[l];
        totals.pressure_y += p.gas_fy[l] - drag_y_out[l];
    }
    return totals;
}

}  // namespace hotbed
