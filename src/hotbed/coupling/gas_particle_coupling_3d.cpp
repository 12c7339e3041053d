// The gas-particle coupling on the 3-D gas grid. See gas_particle_coupling_3d.hpp for the physics and
// gas_particle_coupling.hpp for the 2-D original it follows step by step.
#include "hotbed/coupling/gas_particle_coupling_3d.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/coupling/sphere_box_volume.hpp"
#include "hotbed/coupling/voidage.hpp"

namespace hotbed {

namespace {

std::size_t chunk_count(std::size_t particles) {
    return (particles + ChunkedCellSums3d::kChunk - 1) / ChunkedCellSums3d::kChunk;
}

// One axis of the split: the nearest face f to the centre x (clamped into the grid); the sphere is cut when
// f is an interior face strictly inside it (offset s = (f h - x) / r in (-1, 1)): cells lo = f - 1 and
// hi = f. Otherwise the sphere lies in one cell on this axis (lo = hi), the edge cells reaching to infinity.
struct AxisCut {
    int lo = 0, hi = 0;
    double s = 0.0;
    bool cut = false;
};
inline AxisCut cut_axis(double x, double h, double inv_h, double inv_r, int n) {
    const int f = int(std::fmin(std::fmax(x * inv_h + 0.5, 0.0), double(n)));  // a NaN centre gives face 0
    const double s = (f * h - x) * inv_r;
    if (f > 0 && f < n && std::abs(s) < 1.0) return {f - 1, f, s, true};
    const int c = std::clamp(s > 0.0 ? f - 1 : f, 0, n - 1);
    return {c, c, 0.0, false};
}

// C(u, w) of coupling/voidage.hpp (the fraction in {x < u r, y < w r}) given L(u), L(w), clamped as the 2-D
// deposit clamps it so that all four pieces are >= 0.
inline double quadrant(double u, double w, double lu, double lw) {
    return std::clamp(sphere_quadrant_fraction(u, w), std::max(0.0, lu + lw - 1.0), std::min(lu, lw));
}

// The eight fractions of a sphere cut by one plane on every axis (offsets sx, sy, sz; index bit 0/1/2 = the
// high side on x/y/z), by inclusion-exclusion over the caps L, the quadrants C and the corner
// T = |{x < sx, y < sy, z < sz}| = O(-sx, -sy, -sz) (the mirror image; sphere_box_volume.hpp).
void octant_fractions(double sx, double sy, double sz, double* f) {
    const double lx = sphere_fraction_below(sx), ly = sphere_fraction_below(sy), lz = sphere_fraction_below(sz);
    const double cxy = quadrant(sx, sy, lx, ly), cxz = quadrant(sx, sz, lx, lz), cyz = quadrant(sy, sz, ly, lz);
    const double t = unit_sphere_octant_volume(-sx, -sy, -sz) * (3.0 / (4.0 * kPi));
    const double v[8] = {t,
                         cyz - t,
                         cxz - t,
                         lz - cxz - cyz + t,
                         cxy - t,
                         ly - cxy - cyz + t,
                         lx - cxy - cxz + t,
                         1.0 - lx - ly - lz + cxy + cxz + cyz - t};
    for (int q = 0; q < 8; ++q) f[q] = std::max(0.0, v[q]);  // a grazed corner may round to -1e-17
}

// Appendix B in 3-D: the sphere's exact volume in each cell it overlaps. The cells are at least one diameter
// on every axis, so each axis cuts it at most once and it meets 2^m cells, m the axes that cut it: m = 0 one
// piece; m = 1 the cap L(s) (a cubic); m = 2 the 2-D deposit's quadrant C (fast closed form), the same
// pieces as Appendix B's slab split; m = 3 the octant O of sphere_box_volume.hpp (rare: a sphere on a cell
// edge in all three directions). Fills the first 2^m slots (x fastest, then y, then z); returns 2^m.
int split_sphere(double x, double y, double z, double r, const StaggeredGrid3d& g, CellPieces3d& out) {
    assert(2.0 * r <= g.dx * (1 + 1e-12) && 2.0 * r <= g.dy * (1 + 1e-12) && 2.0 * r <= g.dz * (1 + 1e-12));
    const double inv_r = 1.0 / r;
    const AxisCut a[3] = {cut_axis(x, g.dx, 1.0 / g.dx, inv_r, g.nx), cut_axis(y, g.dy, 1.0 / g.dy, inv_r, g.ny),
                          cut_axis(z, g.dz, 1.0 / g.dz, inv_r, g.nz)};
    const int stride[3] = {1, g.nx, g.nx * g.ny};
    const int base = g.cell(a[0].lo, a[1].lo, a[2].lo);
    int axis[3], m = 0;
    for (int d = 0; d < 3; ++d)
        if (a[d].cut) axis[m++] = d;
    double f[8] = {1.0, 0, 0, 0, 0, 0, 0, 0};  // index bit b: the high side on axis[b]
    if (m == 1) {
        f[0] = sphere_fraction_below(a[axis[0]].s);
        f[1] = 1.0 - f[0];
    } else if (m == 2) {
        const double u = a[axis[0]].s, w = a[axis[1]].s;
        const double lu = sphere_fraction_below(u), lw = sphere_fraction_below(w), c = quadrant(u, w, lu, lw);
        f[0] = c;
        f[1] = lw - c;
        f[2] = lu - c;
        f[3] = std::clamp((1.0 - lu - lw) + c, 0.0, 1.0);
    } else if (m == 3) {
        octant_fractions(a[0].s, a[1].s, a[2].s, f);
    }
    const double volume = sphere_volume_of_radius(r);
    const int used = 1 << m;
    for (int q = 0; q < 8; ++q) {
        int c = base;
        for (int b = 0; b < m; ++b) c += ((q >> b) & 1) * stride[axis[b]];
        out.cell[q] = q < used ? c : base;
        out.volume[q] = q < used ? volume * f[q] : 0.0;
    }
    return used;
}

}  // namespace

ChunkedCellSums3d::ChunkedCellSums3d(std::size_t particles, const StaggeredGrid3d& g)
    : nx_(g.nx), ny_(g.ny), nz_(g.nz), row_cells_(g.nx * g.nz), dy_(g.dy) {
    slot_.resize(g.cell_count());
    for (int k = 0; k < nz_; ++k)
        for (int j = 0; j < ny_; ++j)
            for (int i = 0; i < nx_; ++i) slot_[std::size_t(g.cell(i, j, k))] = (j * nz_ + k) * nx_ + i;
    const std::size_t chunks = chunk_count(particles);
    sums_.assign(chunks * kSums * std::size_t(row_cells_) * std::size_t(std::min(ny_, 4)), 0.0);  // 4 rows to start
    resize(particles);
}

void ChunkedCellSums3d::resize(std::size_t particles) {
    const std::size_t chunks = chunk_count(particles);
    offset_.assign(chunks + 1, 0);
    window_lo_.assign(chunks, 0);
    window_hi_.assign(chunks, -1);
}

void ChunkedCellSums3d::prepare(std::span<const double> y, std::span<const double> r, int threads) {
    const std::size_t n = y.size(), nk = chunks();
    assert(nk * kChunk >= n && r.size() == n);
    const double inv_dy = 1.0 / dy_, top = double(ny_ - 1);
    const double margin = 1e-9 * dy_;  // far above the round-off of the split's face tests
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t k = 0; k < nk; ++k) {
        const std::size_t begin = k * kChunk, end = std::min(n, begin + kChunk);
        double lo = 1e300, hi = -1e300;
        for (std::size_t p = begin; p < end; ++p) {
            lo = std::min(lo, y[p] - r[p]);
            hi = std::max(hi, y[p] + r[p]);
        }
        // the rows of [y - r, y + r] (the edge rows reach to infinity)
        window_lo_[k] = begin < end ? int(std::clamp(std::floor((lo - margin) * inv_dy), 0.0, top)) : 0;
        window_hi_[k] = begin < end ? int(std::clamp(std::floor((hi + margin) * inv_dy), 0.0, top)) : -1;
    }
    for (std::size_t k = 0; k < nk; ++k)
        offset_[k + 1] = offset_[k] + kSums * std::size_t(row_cells_) * std::size_t(window_hi_[k] - window_lo_[k] + 1);
    if (offset_[nk] > sums_.size()) sums_.resize(offset_[nk], 0.0);  // zeros; the rest is zero already
}

void ChunkedCellSums3d::reduce(double* out0, double* out1, double* out2, double* out3, int threads) {
    const int nk = int(chunks());
#pragma omp parallel num_threads(threads)
    {
#pragma omp for schedule(static)
        for (int j = 0; j < ny_; ++j) {
            double acc[kSums * kPiece];  // a piece of the row, the chunks that reach it added in chunk order
            for (int q0 = 0; q0 < row_cells_; q0 += kPiece) {
                const int len = std::min(kPiece, row_cells_ - q0);
                std::fill(acc, acc + kSums * len, 0.0);
                for (int k = 0; k < nk; ++k) {
                    if (j < window_lo_[k] || j > window_hi_[k]) continue;
                    const double* b = sums_.data() + offset_[std::size_t(k)] +
                                      kSums * (std::size_t(j - window_lo_[k]) * std::size_t(row_cells_) + std::size_t(q0));
#pragma omp simd
                    for (int q = 0; q < kSums * len; ++q) acc[q] += b[q];
                }
                for (int q = 0; q < len; ++q) {
                    const int s = q0 + q, layer = s / nx_, i = s - layer * nx_;  // s = layer nx + i
                    const std::size_t c = std::size_t(i) + std::size_t(nx_) * (std::size_t(j) + std::size_t(ny_) * layer);
                    out0[c] = acc[kSums * q];
                    out1[c] = acc[kSums * q + 1];
                    out2[c] = acc[kSums * q + 2];
                    out3[c] = acc[kSums * q + 3];
                }
            }
        }
#pragma omp for schedule(static)
        for (int k = 0; k < nk; ++k)  // zero the chunk's window for the next sums
            std::fill(sums_.data() + offset_[std::size_t(k)], sums_.data() + offset_[std::size_t(k) + 1], 0.0);
    }
}

GasParticleCoupling3d::GasParticleCoupling3d(const StaggeredGrid3d& grid, const CouplingProperties& props,
                                             std::size_t particles)
    : grid_(grid), props_(props), particle_volume_(kPi * props.diameter * props.diameter * props.diameter / 6.0) {
    const std::size_t cells = grid.cell_count();
    for (auto* a : {&solid_volume_, &solid_vx_, &solid_vy_, &solid_vz_, &beta_, &drag_vx_, &drag_vy_, &drag_vz_,
                    &gamma_sum_, &gamma_vx_, &gamma_vy_, &gamma_vz_, &gas_ux_, &gas_uy_, &gas_uz_, &ergun_share_,
                    &sauter_})
        a->assign(cells, 0.0);
    wen_yu_.assign(cells, WenYuCellFactors{});
    if (props.drag_law == DragLaw::beetstra) beetstra_.assign(cells, BeetstraCellFactors{});
    ergun_.assign(cells, 0);
    cell_force_.assign(cells, CellForce{});
    sums_ = ChunkedCellSums3d(particles, grid);
    resize_particles(particles);
}

void GasParticleCoupling3d::resize_particles(std::size_t particles) {
    pieces_.resize(particles);
    coefficient_.resize(particles);
    if (chunk_count(particles) != sums_.chunks()) sums_.resize(particles);
    chunk_totals_.resize(chunk_count(particles));
}

void GasParticleCoupling3d::set_open_fractions(const OpenFractions3d& fr) {
    const StaggeredGrid3d& g = grid_;
    if (fr.empty()) {
        open_volume_.clear();
        redirect_.clear();
        return;
    }
    if (fr.cell.size() != g.cell_count())
        throw Error("GasParticleCoupling3d::set_open_fractions: " + std::to_string(fr.cell.size()) +
                    " cell fractions, the grid has " + std::to_string(g.cell_count()) + " cells");
    open_volume_.assign(g.cell_count(), 0.0);
    redirect_.assign(g.cell_count(), -1);
    for (std::size_t c = 0; c < fr.cell.size(); ++c) open_volume_[c] = fr.cell[c] * g.cell_volume();
    auto same_as_row_below = [&](int j) {  // a cylinder's rows are all alike: search one, shift the rest
        if (j == 0) return false;
        for (int k = 0; k < g.nz; ++k)
            for (int i = 0; i < g.nx; ++i)
                if (fr.cell[std::size_t(g.cell(i, j, k))] != fr.cell[std::size_t(g.cell(i, j - 1, k))]) return false;
        return true;
    };
    for (int j = 0; j < g.ny; ++j) {
        if (same_as_row_below(j)) {
            for (int k = 0; k < g.nz; ++k)
                for (int i = 0; i < g.nx; ++i) {
                    const int c = g.cell(i, j, k);
                    redirect_[std::size_t(c)] = redirect_[std::size_t(c - g.nx)] + g.nx;  // cell(i, j-1, k) + nx
                }
            continue;
        }
        for (int k = 0; k < g.nz; ++k)
            for (int i = 0; i < g.nx; ++i) {
                const int c = g.cell(i, j, k);
                if (fr.cell[std::size_t(c)] > 0.0) {
                    redirect_[std::size_t(c)] = c;
                    continue;
                }
                double best = 1e300;  // the nearest open cell of row j (x-z distance of the centres)
                for (int kk = 0; kk < g.nz; ++kk)
                    for (int ii = 0; ii < g.nx; ++ii) {
                        const int o = g.cell(ii, j, kk);
                        if (!(fr.cell[std::size_t(o)] > 0.0)) continue;
                        const double dx = (ii - i) * g.dx, dz = (kk - k) * g.dz, d2 = dx * dx + dz * dz;
                        if (d2 < best || (d2 == best && o < redirect_[std::size_t(c)])) {
                            best = d2;
                            redirect_[std::size_t(c)] = o;
                        }
                    }
                if (redirect_[std::size_t(c)] < 0)
                    throw Error("GasParticleCoupling3d::set_open_fractions: no cell of row " + std::to_string(j) +
                                " is open");
            }
    }
}

void GasParticleCoupling3d::deposit(const Particles& p, GasFields3d& fields) {
    const std::size_t n = p.size();
    assert(p.dimension == 3 && pieces_.size() == n && sums_.chunks() == chunk_count(n));
    sums_.prepare(p.y, p.radius, props_.threads);
    const double case_radius = 0.5 * props_.diameter;
    const int nk = int(chunk_count(n));
    const int* slot = sums_.slots();
    constexpr int kSums = ChunkedCellSums3d::kSums;
    bool equal = true;
    // Appendix B: per chunk of particles, in particle order, each piece's V and V v into the chunk's window
#pragma omp parallel for schedule(static) num_threads(props_.threads) reduction(&& : equal)
    for (int q = 0; q < nk; ++q) {
        const std::size_t begin = std::size_t(q) * ChunkedCellSums3d::kChunk;
        const std::size_t end = std::min(n, begin + ChunkedCellSums3d::kChunk);
        double* b = sums_.chunk(std::size_t(q));
        const int first = sums_.first_slot(std::size_t(q));
        for (std::size_t l = begin; l < end; ++l) {
            CellPieces3d& s = pieces_[l];
            const int count = split_sphere(p.x[l], p.y[l], p.z[l], p.radius[l], grid_, s);
            if (!redirect_.empty())  // cut cells: a blocked cell's piece to its receiving cell (same row)
                for (int q = 0; q < 8; ++q) s.cell[q] = redirect_[std::size_t(s.cell[q])];
            const double vx = p.vx[l], vy = p.vy[l], vz = p.vz[l];
            for (int k = 0; k < count; ++k) {
                assert(sums_.in_window(std::size_t(q), slot[s.cell[k]]));
                double* c = b + kSums * std::size_t(slot[s.cell[k]] - first);
                const double w = s.volume[k];
                c[0] += w;
                c[1] += w * vx;
                c[2] += w * vy;
                c[3] += w * vz;
            }
        }
        equal = equal && all_equal_to(std::span<const double>(p.radius).subspan(begin, end - begin), case_radius);
    }
    sums_.reduce(solid_volume_.data(), solid_vx_.data(), solid_vy_.data(), solid_vz_.data(), props_.threads);
    const double inv_cell_volume = 1.0 / grid_.cell_volume();
    const int cells = int(solid_volume_.size());
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (int c = 0; c < cells; ++c) {  // the volume-weighted mean velocity; the voidage
        const double inv = solid_volume_[c] > 0.0 ? 1.0 / solid_volume_[c] : 0.0;
        solid_vx_[c] *= inv;
        solid_vy_[c] *= inv;
        solid_vz_[c] *= inv;
        if (open_volume_.empty())
            fields.voidage[c] = voidage_of_solid(solid_volume_[c], inv_cell_volume, props_.min_voidage);
        else  // cut cells: of the open part (blocked: 1, no solid)
            fields.voidage[c] = open_volume_[c] > 0.0
                                    ? voidage_of_solid(solid_volume_[c], 1.0 / open_volume_[c], props_.min_voidage)
                                    : 1.0;
    }
    equal_sizes_ = equal;
    if (!equal_sizes_) sauter_diameters(p);
}

void GasParticleCoupling3d::sauter_diameters(const Particles& p) {
    // d_32 = sum V / sum (V / d) per cell, sum V / d in the deposit's chunks (gamma_* are free until step 2)
    const std::size_t n = p.size();
    const int nk = int(chunk_count(n));
    const int* slot = sums_.slots();
    constexpr int kSums = ChunkedCellSums3d::kSums;
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (int q = 0; q < nk; ++q) {
        const std::size_t begin = std::size_t(q) * ChunkedCellSums3d::kChunk;
        const std::size_t end = std::min(n, begin + ChunkedCellSums3d::kChunk);
        double* b = sums_.chunk(std::size_t(q));
        const int first = sums_.first_slot(std::size_t(q));
        for (std::size_t l = begin; l < end; ++l) {
            const double inv_d = 0.5 / p.radius[l];
            const CellPieces3d& s = pieces_[l];
            for (int k = 0; k < 8; ++k) b[kSums * std::size_t(slot[s.cell[k]] - first)] += s.volume[k] * inv_d;
        }
    }
    sums_.reduce(sauter_.data(), gamma_vx_.data(), gamma_vy_.data(), gamma_vz_.data(), props_.threads);
    for (std::size_t c = 0; c < sauter_.size(); ++c)
        sauter_[c] = sauter_[c] > 0.0 ? solid_volume_[c] / sauter_[c] : props_.diameter;
}

void GasParticleCoupling3d::add_exchanged_voidage(std::span<double> solid_change, std::span<double> voidage) const {
    const double inv_cell_volume = 1.0 / grid_.cell_volume(), lowest = props_.min_voidage;
    if (!redirect_.empty())  // cut cells: the blocked cells' change to their receiving cells first
        for (std::size_t c = 0; c < solid_change.size(); ++c)
            if (redirect_[c] != int(c) && solid_change[c] != 0.0) {
                solid_change[std::size_t(redirect_[c])] += solid_change[c];
                solid_change[c] = 0.0;
            }
    for (std::size_t c = 0; c < solid_change.size(); ++c) {
        if (solid_change[c] == 0.0) continue;
        const double s = solid_volume_[c];
        const double inv_v = open_volume_.empty() ? inv_cell_volume : 1.0 / open_volume_[c];
        voidage[c] += voidage_of_solid(s + solid_change[c], inv_v, lowest) - voidage_of_solid(s, inv_v, lowest);
        solid_change[c] = 0.0;
    }
}

void GasParticleCoupling3d::cell_laws(const GasFields3d& fields) {
    const double rho = props_.gas_density, mu = props_.gas_viscosity, d = props_.diameter;
    const double cell_volume = grid_.cell_volume(), inv_vp = 1.0 / particle_volume_;
    const bool beetstra = props_.drag_law == DragLaw::beetstra;
    // Per cell: the gas velocity at the centre (Eqs. A.13-A.14 with w), the law and its cell factors:
    //   Ergun (A.9, A.15): beta from the cell's 3-component slip and diameter; a piece V_k gets V_k ergun_share_;
    //   Wen-Yu (A.10-A.12): the factors of the case's particle, scaled per particle to its own diameter;
    //   Beetstra: every cell per particle, the cell's part from eps and d_32.
#pragma omp parallel for collapse(2) schedule(static) num_threads(props_.threads)
    for (int k = 0; k < grid_.nz; ++k)
        for (int j = 0; j < grid_.ny; ++j)
            for (int i = 0; i < grid_.nx; ++i) {
                const int c = grid_.cell(i, j, k);
                const CellVelocity3d u = cell_gas_velocity(fields, grid_, i, j, k);  // (A.13)-(A.14)
                gas_ux_[c] = u.x;
                gas_uy_[c] = u.y;
                gas_uz_[c] = u.z;
                const double eps = fields.voidage[c];
                const bool ergun = !beetstra && uses_ergun(eps);
                ergun_[c] = ergun ? 1 : 0;
                if (ergun) {
                    const double sx = u.x - solid_vx_[c], sy = u.y - solid_vy_[c], sz = u.z - solid_vz_[c];
                    beta_[c] = ergun_beta(eps, std::sqrt(sx * sx + sy * sy + sz * sz), rho, mu, cell_diameter(c),
                                          props_.drag_law);  // (A.9), (A.15)
                    drag_vx_[c] = solid_vx_[c];
                    drag_vy_[c] = solid_vy_[c];
                    drag_vz_[c] = solid_vz_[c];
                    const double v = open_volume_.empty() ? cell_volume : open_volume_[c];  // phi V: cut cells
                    ergun_share_[c] = solid_volume_[c] > 0 ? beta_[c] * v / solid_volume_[c] : 0.0;
                    wen_yu_[c] = WenYuCellFactors{};
                } else {
                    ergun_share_[c] = 0.0;
                    if (beetstra)
                        beetstra_[c] = beetstra_cell_factors(eps, rho, mu, cell_diameter(c));
                    else
                        wen_yu_[c] = wen_yu_cell_factors(eps, rho, mu, d, inv_vp, props_.drag_law);
                }
            }
}

// Per particle and piece, in blocks: the coefficients zeroed, then the per-particle law's pieces from a list
// (their sqrt and pow are the cost), each added to its chunk's window; chunks in parallel, added per cell in
// chunk order: the result does not depend on the number of threads.
template <class PerPiece>
void GasParticleCoupling3d::piece_coefficients(const Particles& p, PerPiece per_piece) {
    const std::size_t n = p.size();
    const int nk = int(chunk_count(n));
    const int* slot = sums_.slots();
    constexpr int kSums = ChunkedCellSums3d::kSums;
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (int chunk = 0; chunk < nk; ++chunk) {
        const std::size_t chunk_begin = std::size_t(chunk) * ChunkedCellSums3d::kChunk;
        const std::size_t chunk_end = std::min(n, chunk_begin + ChunkedCellSums3d::kChunk);
        double* sums = sums_.chunk(std::size_t(chunk));  // the deposit's windows (same positions)
        const int first = sums_.first_slot(std::size_t(chunk));
        for (std::size_t start = chunk_begin; start < chunk_end; start += kBlock) {
            const std::size_t end = std::min(chunk_end, start + kBlock);
            int list[8 * kBlock];
            int count = 0;
            for (std::size_t l = start; l < end; ++l) {
                const CellPieces3d& s = pieces_[l];
                for (int k = 0; k < 8; ++k) {
                    coefficient_[l][std::size_t(k)] = 0.0;
                    list[count] = int(8 * (l - start)) + k;
                    count += int(s.volume[k] > 0.0 && !ergun_[s.cell[k]]);
                }
            }
            for (int q = 0; q < count; ++q) {  // in particle and piece order
                const std::size_t l = start + std::size_t(list[q] >> 3);
                const int k = list[q] & 7;
                const int c = pieces_[l].cell[k];
                const double vx = p.vx[l], vy = p.vy[l], vz = p.vz[l];
                const double sx = gas_ux_[c] - vx, sy = gas_uy_[c] - vy, sz = gas_uz_[c] - vz;
                const double slip = std::sqrt(sx * sx + sy * sy + sz * sz);
                const double wg = pieces_[l].volume[k] * per_piece(l, c, slip);  // the part inside the cell
                coefficient_[l][std::size_t(k)] = wg;
                assert(sums_.in_window(std::size_t(chunk), slot[c]));
                double* b = sums + kSums * std::size_t(slot[c] - first);
                b[0] += wg;
                b[1] += wg * vx;
                b[2] += wg * vy;
                b[3] += wg * vz;
            }
        }
    }
}

void GasParticleCoupling3d::exchange_coefficients(const Particles& p, const GasFields3d& fields) {
    const double mu = props_.gas_viscosity, d = props_.diameter;
    cell_laws(fields);
    // gamma_l / V_l of a piece of particle l in the per-particle cell c at slip |u - v_l|, one form per case
    // of the sizes and the law (chosen once, outside the loop): Eqs. (A.10)-(A.12) or Beetstra.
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
    if (props_.drag_law == DragLaw::beetstra)
        piece_coefficients(p, beetstra_any);
    else if (equal_sizes_)
        piece_coefficients(p, wen_yu_equal);
    else
        piece_coefficients(p, wen_yu_mixed);
    sums_.reduce(gamma_sum_.data(), gamma_vx_.data(), gamma_vy_.data(), gamma_vz_.data(), props_.threads);
    const double inv_v = 1.0 / grid_.cell_volume();
    const int cells = int(beta_.size());
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (int c = 0; c < cells; ++c) {  // the gas sees beta = sum w gamma / V, v_s its mean
        if (ergun_[c]) continue;
        const double g = gamma_sum_[c];
        if (open_volume_.empty())
            beta_[c] = g * inv_v;
        else  // cut cells: over the open volume (a blocked cell has no pieces)
            beta_[c] = open_volume_[c] > 0.0 ? g / open_volume_[c] : 0.0;
        drag_vx_[c] = g > 0 ? gamma_vx_[c] / g : 0.0;
        drag_vy_[c] = g > 0 ? gamma_vy_[c] / g : 0.0;
        drag_vz_[c] = g > 0 ? gamma_vz_[c] / g : 0.0;
    }
}

void GasParticleCoupling3d::cell_forces(const GasFields3d& fields) {
    // Per cell, per unit piece volume (N/m^3): the Ergun drag ergun_share (u - v_bar) (0 in per-particle
    // cells, where the piece's own coefficient multiplies u - v_l) and Eq. (A.16)'s f / eps.
#pragma omp parallel for collapse(2) schedule(static) num_threads(props_.threads)
    for (int k = 0; k < grid_.nz; ++k)
        for (int j = 0; j < grid_.ny; ++j)
            for (int i = 0; i < grid_.nx; ++i) {
                const int c = grid_.cell(i, j, k);
                const CellVelocity3d u = cell_gas_velocity(fields, grid_, i, j, k);
                const double inv_eps = 1.0 / fields.voidage[c];
                CellForce& f = cell_force_[c];
                f.ux = u.x;
                f.uy = u.y;
                f.uz = u.z;
                f.drag_x = ergun_share_[c] * (u.x - solid_vx_[c]);
                f.drag_y = ergun_share_[c] * (u.y - solid_vy_[c]);
                f.drag_z = ergun_share_[c] * (u.z - solid_vz_[c]);
                f.press_x = beta_[c] * (u.x - drag_vx_[c]) * inv_eps;
                f.press_y = beta_[c] * (u.y - drag_vy_[c]) * inv_eps;
                f.press_z = beta_[c] * (u.z - drag_vz_[c]) * inv_eps;
            }
}

CouplingTotals GasParticleCoupling3d::particle_forces(Particles& p, const GasFields3d& fields) {
    cell_forces(fields);
    const std::size_t n = p.size();
    assert(p.gas_fz.size() == n);
    const double rho_g = props_.gas_density * kGravity;
    const double buoyancy = particle_volume_ * rho_g;  // V_p rho_g g of the case's particle
    const double* radius = p.radius.data();
    const bool equal = equal_sizes_;
    const CellForce* cf = cell_force_.data();
    const int nk = int(chunk_count(n));
    // Per particle in fixed chunks, the totals per chunk and the chunks in chunk order: independent of threads.
#pragma omp parallel for schedule(static) num_threads(props_.threads)
    for (int q = 0; q < nk; ++q) {
        const std::size_t begin = std::size_t(q) * ChunkedCellSums3d::kChunk;
        const std::size_t end = std::min(n, begin + ChunkedCellSums3d::kChunk);
        CouplingTotals t;
        for (std::size_t l = begin; l < end; ++l) {
            const CellPieces3d& s = pieces_[l];
            const double vx = p.vx[l], vy = p.vy[l], vz = p.vz[l];
            double drag_x = 0, drag_y = 0, drag_z = 0, press_x = 0, press_y = 0, press_z = 0;
            for (int k = 0; k < 8; ++k) {  // unused pieces: volume and coefficient 0
                const CellForce& f = cf[s.cell[k]];
                const double v = s.volume[k], coef = coefficient_[l][std::size_t(k)];
                drag_x += v * f.drag_x + coef * (f.ux - vx);
                drag_y += v * f.drag_y + coef * (f.uy - vy);
                drag_z += v * f.drag_z + coef * (f.uz - vz);
                // Eq. (A.16): -V_p grad p = V_p (f / eps - rho_g g), f the cell's drag per unit volume
                press_x += v * f.press_x;
                press_y += v * f.press_y;
                press_z += v * f.press_z;
            }
            press_y += equal ? buoyancy : sphere_volume_of_radius(radius[l]) * rho_g;  // V_l rho_g g
            p.gas_fx[l] = drag_x + press_x;
            p.gas_fy[l] = drag_y + press_y;
            p.gas_fz[l] = drag_z + press_z;
            t.drag_x += drag_x;
            t.drag_y += drag_y;
            t.drag_z += drag_z;
            t.pressure_x += press_x;
            t.pressure_y += press_y;
            t.pressure_z += press_z;
        }
        chunk_totals_[std::size_t(q)] = t;
    }
    CouplingTotals totals;
    for (int q = 0; q < nk; ++q) {
        const CouplingTotals& t = chunk_totals_[std::size_t(q)];
        totals.drag_x += t.drag_x;
        totals.drag_y += t.drag_y;
        totals.drag_z += t.drag_z;
        totals.pressure_x += t.pressure_x;
        totals.pressure_y += t.pressure_y;
        totals.pressure_z += t.pressure_z;
    }
    return totals;
}

void add_sphere_volume(double x, double y, double z, double r, double sign, const StaggeredGrid3d& g,
                       std::span<double> solid_volume) {
    CellPieces3d s;
    const int count = split_sphere(x, y, z, r, g, s);
    for (int k = 0; k < count; ++k) solid_volume[std::size_t(s.cell[k])] += sign * s.volume[k];
}

int first_cell_without_voidage(std::span<const double> solid_volume, const StaggeredGrid3d& g) {
    const double inv_cell_volume = 1.0 / g.cell_volume();
    for (std::size_t c = 0; c < solid_volume.size(); ++c) {
        const double eps = 1.0 - solid_volume[c] * inv_cell_volume;
        if (!(eps > 0.0 && eps <= 1.0)) return int(c);
    }
    return -1;
}

int first_cell_without_voidage(std::span<const double> solid_volume, const StaggeredGrid3d& g,
                               const OpenFractions3d& fr) {
    if (fr.empty()) return first_cell_without_voidage(solid_volume, g);
    for (std::size_t c = 0; c < solid_volume.size(); ++c) {
        const double v = fr.cell[c] * g.cell_volume();
        const double eps = v > 0.0 ? 1.0 - solid_volume[c] / v : (solid_volume[c] == 0.0 ? 1.0 : -1.0);
        if (!(eps > 0.0 && eps <= 1.0)) return int(c);
    }
    return -1;
}

}  // namespace hotbed
