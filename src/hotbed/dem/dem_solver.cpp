#include "hotbed/dem/dem_solver.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "hotbed/core/error.hpp"
#include "hotbed/core/simd.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

DemSolver::DemSolver(const ContactModel& model, const Box& box, double dt, double gravity, double skin, int threads)
    : model_(model), box_(box), dt_(dt), gravity_(gravity), skin_(skin),
      threads_(threads > 0 ? threads : omp_get_max_threads()), history_(normal_law_has_history(model.normal)) {
    spring_ = &pair_fields_.add("spring").values;
    spring_y_ = &pair_fields_.add("spring_y", true).values;
    spring_z_ = &pair_fields_.add("spring_z", true).values;
    // a law that holds its contacts beyond zero overlap (JKR): 1 where the pair has touched and still holds
    if (history_) held_ = &pair_fields_.add("held").values;
}

// The kernels of the laws Laws... (forces_of for each), as [law][uniform][rolling].
template <bool kPart, int kDim, class... Laws>
constexpr DemSolver::KernelRows DemSolver::kernel_rows(NormalLawList<Laws...>) {
    return {{{{{&DemSolver::forces_of<Laws, false, false, kDim, kPart>, &DemSolver::forces_of<Laws, false, true, kDim, kPart>},
               {&DemSolver::forces_of<Laws, true, false, kDim, kPart>, &DemSolver::forces_of<Laws, true, true, kDim, kPart>}}}...}};
}

void DemSolver::choose_kernel(const Particles& p) {
    // Equal spheres (the paper's assumption 2) take the sizes as constants; the composition's kernel is
    // picked here, once: no branch on the model inside the loops.
    const std::size_t n = p.size();
    uniform_ = true;
    for (std::size_t i = 1; i < n && uniform_; ++i)
        uniform_ = p.radius[i] == p.radius[0] && p.mass[i] == p.mass[0] && p.inertia[i] == p.inertia[0];
    uniform_radius_ = n ? p.radius[0] : 0.0;
    uniform_mass_ = n ? p.mass[0] : 0.0;
    uniform_inertia_ = n ? p.inertia[0] : 0.0;
    // rolling: each contact stops at most its share of the rolling in a step (rolling_stop_steps), from the
    // bed's extreme sizes now (growth and feed change them)
    if (model_.rolling && n) {
        const auto [i_min, i_max] = std::minmax_element(p.inertia.begin(), p.inertia.end());
        rolling_stop_time_ =
            dt_ * rolling_stop_steps(p.dimension, p.min_radius(), p.max_radius(), *i_min, *i_max);
    }
    // [pair part][2-D, 3-D box, 3-D cylinder][normal law][uniform][rolling], generated from the list of laws
    // (NormalLaws)
    static constexpr std::array<std::array<KernelRows, 3>, 2> kernels{
        {{kernel_rows<false, 2>(NormalLaws{}), kernel_rows<false, 3>(NormalLaws{}),
          kernel_rows<false, kCylinderDim>(NormalLaws{})},
         {kernel_rows<true, 2>(NormalLaws{}), kernel_rows<true, 3>(NormalLaws{}),
          kernel_rows<true, kCylinderDim>(NormalLaws{})}}};
    dimension_ = p.dimension;
    if (box_.cylinder && dimension_ != 3) throw Error("a cylindrical bed is 3-D (bed.dimension = 3)");
    const std::size_t space = dimension_ == 3 ? (box_.cylinder ? 2 : 1) : 0;
    forces_ = kernels[0][space][std::size_t(model_.normal)][uniform_][model_.rolling];
    forces_part_ = kernels[1][space][std::size_t(model_.normal)][uniform_][model_.rolling];
}

double DemSolver::held_reach(double r_max) const {
    // |delta_c| = (27/256 R* c^4)^(1/3) (JkrNormal::holds), largest for the largest pair, R* = r_max / 2
    const double c2 = model_.pair.adhesion * model_.pair.adhesion;
    return std::cbrt(27.0 / 256.0 * 0.5 * r_max * c2 * c2);
}

void DemSolver::attach_pair_part(PairForcePart& part) {
    if (pair_part_) throw Error("the DEM takes one pair part");
    pair_part_ = &part;
    part.add_rows(pair_fields_);  // its per-pair histories (dem/pair_part.hpp)
}

void DemSolver::initialise(Particles& p) {
    const std::size_t n = p.size();
    choose_kernel(p);
    pair_fields_.set_dimension(dimension_);
    // a law that holds its contacts beyond zero overlap (JKR, down to delta_c at the largest R*): the list must
    // keep every held pair (check_case_physics names the keys)
    if (history_ && !(held_reach(p.max_radius()) < skin_))
        throw Error(fmt::format("the contacts hold {} m apart, beyond the neighbour skin ({} m)",
                                held_reach(p.max_radius()), skin_));
    if (pair_part_) pair_part_->check_reach(skin_);
    // Cells no smaller than the longest list distance, 2 r_max + skin.
    set_cells(2.0 * p.max_radius() + skin_);
    grown_since_build_ = 0;
    cell_of_.resize(n);
    order_.resize(n);
    row_start_.assign(n + 1, 0);
    row_count_.assign(n, 0);
    candidates_.assign(n * kCandidates, 0);
    x_built_.assign(n, 0.0);
    y_built_.assign(n, 0.0);
    z_built_.assign(dimension_ == 3 ? n : 0, 0.0);
    replaced_ = false;
    // Room for ~8 half-list partners per particle before the first rebuild grows it.
    partner_.reserve(8 * n);
    pair_row_.reserve(8 * n);
    pair_origin_.reserve(8 * n);
    pair_fields_.reserve(8 * n);
    near_wall_.assign(n, 0);
    old_row_start_.assign(n + 1, 0);
    old_partner_.reserve(8 * n);
    col_start_.assign(n + 1, 0);
    part_total_.assign(std::size_t(threads_), 0);
    speed_.assign(std::size_t(threads_), ThreadSpeed{});
    share_.assign(std::size_t(threads_), 0.0);
    pair_fx_.reserve(8 * n);
    pair_fy_.reserve(8 * n);
    pair_ft_.reserve(8 * n);
    if (model_.rolling) pair_roll_.reserve(8 * n);
    if (dimension_ == 3) {
        if (!(box_.depth >= 2.0 * p.max_radius()))
            throw Error(fmt::format("the slab ({} m deep) is thinner than its largest particle ({} m)", box_.depth,
                                    2.0 * p.max_radius()));
        for (auto* a : {&pair_fz_, &pair_tx_, &pair_ty_}) a->reserve(8 * n);
        if (model_.rolling || pair_part_) pair_roll_x_.reserve(8 * n), pair_roll_y_.reserve(8 * n);
    }
    col_pair_.reserve(8 * n);
    rebuild(p);
    compute_forces(p);
}

void DemSolver::set_cells(double cutoff) {
    cutoff_ = cutoff;
    ncx_ = std::max(1, int(std::floor(box_.width / cutoff_)));
    ncy_ = std::max(1, int(std::floor(box_.height / cutoff_)));
    cell_w_ = box_.width / ncx_;
    cell_h_ = box_.height / ncy_;
    // Columns through the depth make each particle scan about 4.5 columns of ncz cells; cells through the
    // depth make it scan about 13.5 cells (half of its own and the next in its column, three in the right
    // column, nine in the row above) in five ranges instead of two: fewer candidates from 4 cells deep,
    // worth the ranges' overhead from about 5 (kMinDepthCells).
    const int depth_cells = dimension_ == 3 ? int(std::floor(box_.depth / cutoff_)) : 1;
    ncz_ = depth_cells >= kMinDepthCells ? depth_cells : 1;
    cell_d_ = dimension_ == 3 ? box_.depth / ncz_ : 1.0;
    const std::size_t cells = std::size_t(ncx_) * std::size_t(ncy_) * std::size_t(ncz_);
    cell_start_.assign(cells + 1, 0);
    cell_cursor_.assign(cells, 0);
}

void DemSolver::sizes_changed(Particles& p, double grown) {
    choose_kernel(p);
    grown_since_build_ += std::max(grown, 0.0);
    const double r_max = p.max_radius();
    if (dimension_ == 3 && !(box_.depth >= 2.0 * r_max))
        throw Error(fmt::format("a particle grew to {} m, thicker than the slab ({} m deep)", 2.0 * r_max, box_.depth));
    // the list in use stays valid (it was built with cells wide enough); the next rebuild bins into these
    if (2.0 * r_max + skin_ > cutoff_) set_cells(2.2 * r_max + skin_);
}

void DemSolver::fit_particle_count(std::size_t n) {
    cell_of_.resize(n);
    order_.resize(n);
    row_count_.resize(n);
    candidates_.resize(n * kCandidates);
    x_built_.resize(n);
    y_built_.resize(n);
    z_built_.resize(dimension_ == 3 ? n : 0);
    near_wall_.resize(n);
    col_start_.resize(n + 1);
}

void DemSolver::particles_replaced(Particles& p, std::span<const std::int32_t> from) {
    sizes_changed(p, 0.0);
    fit_particle_count(p.size());
    replaced_from_.assign(from.begin(), from.end());
    replaced_ = true;
    rebuild(p);
    replaced_ = false;
    replaced_rebuild_ = rebuild_count_;
    if (pair_part_) pair_part_->histories_changed();  // (a withdrawn particle took its pairs' histories)
}

int DemSolver::wall_flags(double x, double y, double z, double r) const {
    const double reach = r + skin_;  // > r + skin/2, the farthest a particle can get before a rebuild
    if (box_.cylinder) {  // the round wall (bit kWallLeft) where rho > R - (r + skin), the plate and the top
        const double radius = 0.5 * box_.width, dx = x - radius, dz = z - radius;
        return (dx * dx + dz * dz > (radius - reach) * (radius - reach) || radius < reach ? 1 << kWallLeft : 0) |
               (y < reach ? 1 << kWallBottom : 0) | (y > box_.height - reach ? 1 << kWallTop : 0);
    }
    const int slab = dimension_ == 3 ? (z < reach ? 1 << kWallFront : 0) | (z > box_.depth - reach ? 1 << kWallBack : 0)
                                     : 0;
    return (x < reach ? 1 << kWallLeft : 0) | (x > box_.width - reach ? 1 << kWallRight : 0) |
           (y < reach ? 1 << kWallBottom : 0) | (y > box_.height - reach ? 1 << kWallTop : 0) | slab;
}

void DemSolver::mark_wall_candidates(const Particles& p) {
    const std::size_t n = x_built_.size();
    for (std::size_t i = 0; i < n; ++i)
        near_wall_[i] = std::uint8_t(wall_flags(x_built_[i], y_built_[i], dimension_ == 3 ? z_built_[i] : 0.0, p.radius[i]));
}

void DemSolver::bin(const Particles& p) {
    const std::size_t n = p.size();
    const double inv_w = 1.0 / cell_w_, inv_h = 1.0 / cell_h_;
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    std::int32_t* __restrict cell_of = cell_of_.data();
    const int ncx = ncx_, ncy = ncy_, ncz = ncz_;
    if (ncz > 1) {  // cells through the slab's depth: cz + ncz (cx + ncx cy)
        const double* __restrict z = p.z.data();
        const double inv_d = 1.0 / cell_d_;
#pragma omp parallel for simd num_threads(threads_) schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const int cx = std::clamp(int(x[i] * inv_w), 0, ncx - 1);
            const int cy = std::clamp(int(y[i] * inv_h), 0, ncy - 1);
            const int cz = std::clamp(int(z[i] * inv_d), 0, ncz - 1);
            cell_of[i] = cz + ncz * (cx + ncx * cy);
        }
    } else {
#pragma omp parallel for simd num_threads(threads_) schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const int cx = std::clamp(int(x[i] * inv_w), 0, ncx - 1);
            const int cy = std::clamp(int(y[i] * inv_h), 0, ncy - 1);
            cell_of[i] = cx + ncx * cy;
        }
    }
    std::fill(cell_start_.begin(), cell_start_.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of[i] + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
}

// The cell grid and the particles as the list build reads them: each particle's candidate ranges and the
// distance test of a pair (the same expressions wherever the build tests a pair).
struct DemSolver::ListGeometry {
    const double* x;
    const double* y;
    const double* z;  // in a 3-D slab; null in 2-D
    const double* rad;
    const std::int32_t* cell_start;
    int ncx, ncy, ncz;
    double inv_w, inv_h, inv_d, skin;

    // whether j lies within r_i + r_j + skin of i (for equal spheres, 2 r + skin)
    [[gnu::always_inline]] bool listed(std::size_t i, std::int32_t j) const {
        const double dx = x[j] - x[i], dy = y[j] - y[i];
        const double dz = z ? z[j] - z[i] : 0.0;
        const double c = rad[i] + rad[j] + skin;
        return dx * dx + dy * dy + dz * dz < c * c;
    }
    // The candidate ranges [range[r], range[r + 1]) of particle i; returns the number of bounds. In a 3-D
    // slab a few cells deep the cells are columns through the depth: the same ranges, and z in the
    // distance; in a deeper one (ncz > 1) each column's ranges run over the cells cz - 1 to cz + 1.
    [[gnu::always_inline]] int ranges(std::size_t i, std::int32_t range[kMaxRanges]) const {
        // the cell's column and row as bin() computed them (cell_of_ is in the order before the sort)
        const int cx = std::clamp(int(x[i] * inv_w), 0, ncx - 1), cy = std::clamp(int(y[i] * inv_h), 0, ncy - 1);
        if (ncz > 1) {
            // the own column's cells cz and cz + 1 after i; cz - 1 to cz + 1 of the right column and of the
            // three columns of the row above (the other neighbours list i in their rows)
            const int cz = std::clamp(int(z[i] * inv_d), 0, ncz - 1);
            const int z_lo = std::max(cz - 1, 0), z_hi = std::min(cz + 1, ncz - 1);
            auto column = [&](int ux, int uy) { return ncz * (ux + ncx * uy); };
            int k = 0;
            range[k++] = std::int32_t(i) + 1;
            range[k++] = cell_start[column(cx, cy) + z_hi + 1];
            if (cx + 1 < ncx) {
                range[k++] = cell_start[column(cx + 1, cy) + z_lo];
                range[k++] = cell_start[column(cx + 1, cy) + z_hi + 1];
            }
            if (cy + 1 < ncy)
                for (int ux = std::max(cx - 1, 0); ux <= std::min(cx + 1, ncx - 1); ++ux) {
                    range[k++] = cell_start[column(ux, cy + 1) + z_lo];
                    range[k++] = cell_start[column(ux, cy + 1) + z_hi + 1];
                }
            return k;
        }
        const int c = cx + ncx * cy;
        range[0] = std::int32_t(i) + 1;
        range[1] = cell_start[c + (cx + 1 < ncx ? 2 : 1)];
        if (cy + 1 < ncy) {
            const int up = c + ncx;
            range[2] = cell_start[up - (cx > 0 ? 1 : 0)];
            range[3] = cell_start[up + (cx + 1 < ncx ? 2 : 1)];
            return 4;
        }
        return 2;
    }
};

void DemSolver::rebuild(Particles& p) {
    const std::size_t n = p.size();
    grown_since_build_ = 0;
    // The list as it was, in the old order, to carry the pair histories over.
    const bool carry = !partner_.empty();
    old_row_start_.swap(row_start_);
    old_partner_.swap(partner_);
    pair_fields_.keep_old();
    row_start_.resize(n + 1);  // the old list may have had another count (particles_replaced)
    sort_by_cell(p);
    const ListGeometry g{p.x.data(), p.y.data(), dimension_ == 3 ? p.z.data() : nullptr, p.radius.data(),
                         cell_start_.data(), ncx_, ncy_, ncz_, 1.0 / cell_w_, 1.0 / cell_h_, 1.0 / cell_d_, skin_};
    const bool overflow = count_partners(g, n);
    row_start_[0] = 0;
    for (std::size_t i = 0; i < n; ++i) row_start_[i + 1] = row_start_[i] + row_count_[i];
    resize_pair_arrays();
    balance_threads();
    transpose(fill_list(p, g, overflow, carry));
    ++rebuild_count_;
    ++stats_.rebuilds;
}

void DemSolver::sort_by_cell(Particles& p) {
    // Sort by cell (counting sort, stable): order_[k] = old index of the particle that goes to k.
    const std::size_t n = p.size();
    bin(p);
    std::copy(cell_start_.begin(), cell_start_.end() - 1, cell_cursor_.begin());
    for (std::size_t i = 0; i < n; ++i) order_[cell_cursor_[cell_of_[i]]++] = std::int32_t(i);
    // the previous split, or equal shares before the first list: the new one is close to it
    if (thread_first_.size() != std::size_t(threads_) + 1 || std::size_t(thread_first_.back()) != n) {
        thread_first_.resize(std::size_t(threads_) + 1);
        for (int t = 0; t <= threads_; ++t) thread_first_[std::size_t(t)] = std::int32_t(n * std::size_t(t) / std::size_t(threads_));
    }
    p.permute(order_, spares_, thread_first_);
}

bool DemSolver::count_partners(const ListGeometry& g, std::size_t n) {
    // Half list: the partners j > i of the own cell and the right neighbour, and the three cells of the row
    // above. Sorted row by row, both are contiguous ranges of particles: [i+1, end of the right cell) and
    // [start of the upper-left cell, end of the upper-right cell). One branch-free pass writes each
    // particle's partners into kCandidates slots of its own; rows are then packed. A row with more
    // partners than that (a tight cluster; a packed 2-D bed has 3) falls back to a counting pass.
    std::int32_t* __restrict slots = candidates_.data();
    std::int32_t* __restrict row_count = row_count_.data();
    int overflow = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : overflow)
    for (std::size_t i = 0; i < n; ++i) {
        std::int32_t range[kMaxRanges];
        const int bounds = g.ranges(i, range);
        std::int32_t* out = slots + i * kCandidates;
        std::int32_t count = 0;
        bool full = false;
        for (int r = 0; r < bounds && !full; r += 2)
            for (std::int32_t j = range[r]; j < range[r + 1]; ++j) {
                out[count] = j;
                count += g.listed(i, j) ? 1 : 0;
                if (count == kCandidates) {
                    full = true;
                    break;
                }
            }
        if (full) overflow = 1;
        row_count[i] = count;
    }
    if (overflow) {  // count exactly, then fill (two passes, no slot limit)
#pragma omp parallel for num_threads(threads_) schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            std::int32_t range[kMaxRanges], count = 0;
            const int bounds = g.ranges(i, range);
            for (int r = 0; r < bounds; r += 2)
                for (std::int32_t j = range[r]; j < range[r + 1]; ++j) count += g.listed(i, j) ? 1 : 0;
            row_count[i] = count;
        }
    }
    return overflow != 0;
}

std::int32_t DemSolver::fill_list(Particles& p, const ListGeometry& g, bool overflow, bool carry) {
    // Per particle, in one pass on the threads' shares: its row of partners; the origin of every pair that
    // was in the old list (pair (i, j) was pair (order[i], order[j]), in the row of the smaller of the two
    // old indices; after particles_replaced through the index each had before the change, -1 new); the
    // positions of the build; the walls it may reach before the next rebuild (the others skip the wall law
    // and their wall springs are zero: not touching a wall now). Then each share's pairs take every pair
    // field's value from their origins (PairFields::carry), while they are in the thread's cache.
    std::int32_t* __restrict partner = partner_.data();
    const std::int32_t* row_start = row_start_.data();
    const std::int32_t* __restrict order = order_.data();
    const std::int32_t* __restrict replaced_from = replaced_ ? replaced_from_.data() : nullptr;
    const std::int32_t* __restrict old_row = old_row_start_.data();
    const std::int32_t* __restrict old_partner = old_partner_.data();
    const std::int32_t* __restrict slots = candidates_.data();
    const std::int32_t* __restrict row_count = row_count_.data();
    std::int32_t* __restrict pair_row = pair_row_.data();
    std::int32_t* __restrict pair_origin = pair_origin_.data();
    double* __restrict x0 = x_built_.data();
    double* __restrict y0 = y_built_.data();
    std::uint8_t* __restrict near_wall = near_wall_.data();
    double* wall_spring[kWallCount] = {p.wall_spring[0].data(), p.wall_spring[1].data(), p.wall_spring[2].data(),
                                       p.wall_spring[3].data()};
    // 3-D: the build's z, the slab walls' springs (each wall's springs are zeroed together with its flag)
    const bool slab = dimension_ == 3;
    double* __restrict z0 = z_built_.data();
    double* wall_spring_z[kWallCount] = {};
    double* slab_spring[2][2] = {};
    if (slab) {
        for (int wall = 0; wall < kWallCount; ++wall) wall_spring_z[wall] = p.wall_spring_z[wall].data();
        slab_spring[0][0] = p.front_spring_x.data(), slab_spring[0][1] = p.front_spring_y.data();
        slab_spring[1][0] = p.back_spring_x.data(), slab_spring[1][1] = p.back_spring_y.data();
    }
    const std::int32_t* first = thread_first_.data();
    const int parts = threads_;
    std::int32_t span = 0;  // the largest partner - row distance (transpose)
#pragma omp parallel num_threads(threads_) reduction(max : span)
    {
        const int team = omp_get_num_threads(), me = omp_get_thread_num();
        for (int part = me; part < parts; part += team) {
            for (std::int32_t i = first[part]; i < first[part + 1]; ++i) {
                std::int32_t k = row_start[i];
                if (!overflow) {
                    const std::int32_t* in = slots + std::size_t(i) * kCandidates;
                    for (std::int32_t q = 0; q < row_count[i]; ++q) partner[k + q] = in[q];
                } else {
                    std::int32_t range[kMaxRanges];
                    const int bounds = g.ranges(std::size_t(i), range);
                    for (int r = 0; r < bounds; r += 2)
                        for (std::int32_t j = range[r]; j < range[r + 1]; ++j)
                            if (g.listed(std::size_t(i), j)) partner[k++] = j;
                }
                for (std::int32_t m = row_start[i]; m < row_start[i + 1]; ++m) {
                    std::int32_t origin = -1;
                    std::int32_t a = order[i], b = order[partner[m]];
                    if (replaced_from) a = replaced_from[a], b = replaced_from[b];
                    if (carry && a >= 0 && b >= 0) {
                        if (a > b) std::swap(a, b);
                        for (std::int32_t q = old_row[a]; q < old_row[a + 1]; ++q)
                            if (old_partner[q] == b) {
                                origin = q;
                                break;
                            }
                    }
                    pair_origin[m] = origin;
                    pair_row[m] = i;
                    span = std::max(span, partner[m] - i);
                }
                const double xb = g.x[i], yb = g.y[i], zb = slab ? g.z[i] : 0.0;
                x0[i] = xb;
                y0[i] = yb;
                if (slab) z0[i] = zb;
                const int flags = wall_flags(xb, yb, zb, g.rad[i]);
                near_wall[i] = std::uint8_t(flags);
                for (int wall = 0; wall < kWallCount; ++wall)
                    if (!(flags & (1 << wall))) {
                        wall_spring[wall][i] = 0.0;
                        if (slab) wall_spring_z[wall][i] = 0.0;
                    }
                if (slab)
                    for (int side = 0; side < 2; ++side)
                        if (!(flags & (1 << (kWallFront + side)))) slab_spring[side][0][i] = slab_spring[side][1][i] = 0.0;
            }
            pair_fields_.carry(pair_origin, std::size_t(row_start[first[part]]), std::size_t(row_start[first[part + 1]]));
        }
    }
    return span;
}

void DemSolver::resize_pair_arrays() {
    const std::size_t pairs = std::size_t(row_start_.back());
    partner_.resize(pairs);
    pair_fields_.resize(pairs);
    pair_fx_.resize(pairs);
    pair_fy_.resize(pairs);
    pair_ft_.resize(pairs);
    if (model_.rolling || pair_part_) pair_roll_.resize(pairs);  // a pair part's moments (sintering's bonds)
    if (dimension_ == 3) {
        for (auto* a : {&pair_fz_, &pair_tx_, &pair_ty_}) a->resize(pairs);
        if (model_.rolling || pair_part_) pair_roll_x_.resize(pairs), pair_roll_y_.resize(pairs);
    }
    // without rolling resistance the kernel writes no moments: a pair part's start from zero in the new list
    // (and the part sets back to zero those it stops writing, dem/pair_part.hpp)
    if (pair_part_ && !model_.rolling) {
        std::fill(pair_roll_.begin(), pair_roll_.end(), 0.0);
        std::fill(pair_roll_x_.begin(), pair_roll_x_.end(), 0.0);
        std::fill(pair_roll_y_.begin(), pair_roll_y_.end(), 0.0);
    }
    pair_row_.resize(pairs);
    pair_origin_.resize(pairs);
    col_pair_.resize(pairs);
    if (pair_part_) pair_part_->list_rebuilt(pairs, dimension_);
}

void DemSolver::build_transpose() {
    resize_pair_arrays();
    balance_threads();
    const std::int32_t* __restrict row = row_start_.data();
    const std::int32_t* __restrict partner = partner_.data();
    std::int32_t* __restrict pair_row = pair_row_.data();
    const std::int32_t* first = thread_first_.data();
    const int parts = threads_;
    std::int32_t span = 0;
#pragma omp parallel num_threads(threads_) reduction(max : span)
    {
        const int team = omp_get_num_threads(), me = omp_get_thread_num();
        for (int part = me; part < parts; part += team)
            for (std::int32_t i = first[part]; i < first[part + 1]; ++i)
                for (std::int32_t m = row[i]; m < row[i + 1]; ++m) {
                    pair_row[m] = i;
                    span = std::max(span, partner[m] - i);
                }
    }
    transpose(span);
}

void DemSolver::transpose(std::int32_t span) {
    // The transposed list: for each particle j, the pairs m in which it is the partner, in increasing m
    // (what a counting sort of the pairs by partner gives). Each thread builds it for its own particles
    // [a, b): their pairs come from the rows i in [a - span, b), span the largest partner - row distance.
    const std::size_t n = row_start_.size() - 1;
    const std::int32_t* __restrict row = row_start_.data();
    const std::int32_t* __restrict partner = partner_.data();
    std::int32_t* __restrict col_start = col_start_.data();
    std::int32_t* __restrict col_pair = col_pair_.data();
    std::int32_t* __restrict count = row_count_.data();  // pairs as partner, then the insertion cursor
    const std::int32_t* first = thread_first_.data();
    const int parts = threads_;
    std::int64_t* part_total = part_total_.data();
#pragma omp parallel num_threads(threads_)
    {
        const int team = omp_get_num_threads(), me = omp_get_thread_num();
        for (int part = me; part < parts; part += team) {
            const std::int32_t a = first[part], b = first[part + 1];
            part_total[part] = 0;
            if (a == b) continue;
            for (std::int32_t j = a; j < b; ++j) count[j] = 0;
            for (std::int32_t m = row[std::max<std::int32_t>(0, a - span)]; m < row[b]; ++m) {
                const std::int32_t j = partner[m];
                const bool ours = std::uint32_t(j - a) < std::uint32_t(b - a);
                count[ours ? j : a] += ours ? 1 : 0;  // no branch, and no write outside [a, b)
            }
            std::int64_t total = 0;
            for (std::int32_t j = a; j < b; ++j) total += count[j];
            part_total[part] = total;
        }
#pragma omp barrier
        for (int part = me; part < parts; part += team) {
            const std::int32_t a = first[part], b = first[part + 1];
            std::int64_t start = 0;  // the pairs whose partner comes before a
            for (int q = 0; q < part; ++q) start += part_total[q];
            for (std::int32_t j = a; j < b; ++j) {
                col_start[j] = std::int32_t(start);
                start += count[j];
                count[j] = col_start[j];
            }
            for (std::int32_t m = row[std::max<std::int32_t>(0, a - span)]; m < row[b]; ++m) {
                const std::int32_t j = partner[m];
                if (std::uint32_t(j - a) < std::uint32_t(b - a)) col_pair[count[j]++] = m;
            }
        }
    }
    col_start_[n] = row_start_[n];
}

void DemSolver::balance_threads() {
    // Thread t takes particles [thread_first_[t], thread_first_[t+1]): shares of the work (particles +
    // pairs; a particle's integration and gather cost about what a pair's force does) in proportion to the
    // speed each thread showed in forces() since the last split. Cores are not equally fast (a virtual
    // machine's neighbours, a laptop's efficiency cores): on this project's VM one core ran 35 % slower
    // than the other for minutes, and the other waited a third of the time. Only the split follows the
    // clock; every result is the same for any split.
    const std::int64_t n = std::int64_t(row_start_.size()) - 1, total = n + row_start_[n];
    const int parts = threads_;
    bool measured = parts > 1;
    for (int t = 0; t < parts; ++t) measured = measured && speed_[std::size_t(t)].busy > 0.0;
    double rate_sum = 0.0;
    for (int t = 0; t < parts; ++t) {
        ThreadSpeed& s = speed_[std::size_t(t)];
        if (measured) {
            const double rate = s.work / s.busy;
            s.rate = s.rate > 0.0 ? 0.5 * (s.rate + rate) : rate;  // smoothed over two splits
        }
        s.busy = s.work = 0.0;
        rate_sum += s.rate;
    }
    std::vector<double>& share = share_;  // cumulative, preallocated
    double cumulative = 0.0;
    for (int t = 0; t < parts; ++t) {
        const double even = 1.0 / parts;
        const double r = rate_sum > 0.0 ? speed_[std::size_t(t)].rate / rate_sum : even;
        cumulative += std::clamp(r, 0.5 * even, 1.5 * even);
        share[std::size_t(t)] = cumulative;
    }
    thread_first_.assign(std::size_t(threads_) + 1, std::int32_t(n));
    thread_first_[0] = 0;
    std::int64_t i = 0;
    for (int t = 1; t < parts; ++t) {
        const std::int64_t target = std::int64_t(double(total) * share[std::size_t(t - 1)] / cumulative);
        while (i < n && i + row_start_[i] < target) ++i;
        thread_first_[t] = std::int32_t(i);
    }
}

void DemSolver::save_state(StateWriter& w) const {
    w.tag("DEML");
    w.vec(row_start_);
    w.vec(partner_);
    w.vec(x_built_);
    w.vec(y_built_);
    w.vec(z_built_);
    w.i64(rebuild_count_);
    w.f64(stats_.max_overlap_ratio);
    w.i32(stats_.rebuilds);
    w.f64(cutoff_);  // the cells (widened by growth) and the growth since the list was built
    w.f64(grown_since_build_);
    pair_fields_.save_state(w);  // every per-pair history: the rows of the parts that are on
}

void DemSolver::load_state(StateReader& r, const Particles& p) {
    r.expect_tag("DEML");
    const std::size_t n = p.size();
    fit_particle_count(n);  // a bed of continuous operation holds another count than the case's
    r.vec_exact(row_start_, n + 1, "the pair list rows");
    r.vec(partner_);
    r.vec_exact(x_built_, n, "the list positions");
    r.vec_exact(y_built_, n, "the list positions");
    r.vec_exact(z_built_, dimension_ == 3 ? n : 0, "the list positions");
    if (row_start_[0] != 0 || std::size_t(row_start_[n]) != partner_.size()) r.fail("inconsistent pair list");
    for (std::size_t i = 0; i < n; ++i) {
        if (row_start_[i + 1] < row_start_[i]) r.fail("inconsistent pair list");
        for (std::int32_t k = row_start_[i]; k < row_start_[i + 1]; ++k)
            if (partner_[k] <= std::int32_t(i) || std::size_t(partner_[k]) >= n) r.fail("a pair partner out of range");
    }
    rebuild_count_ = r.i64();
    stats_.max_overlap_ratio = r.f64();
    stats_.rebuilds = r.i32();
    const double cutoff = r.f64();
    grown_since_build_ = r.f64();
    if (!(cutoff > 0.0) || !(grown_since_build_ >= 0.0)) r.fail("the neighbour cells are not positive");
    if (cutoff != cutoff_) set_cells(cutoff);
    choose_kernel(p);  // the saved sizes (grown particles differ from the placed ones)
    build_transpose();  // sizes the pair arrays
    std::fill(pair_origin_.begin(), pair_origin_.end(), -1);  // the list before this one is not known
    pair_fields_.load_state(r);
    if (pair_part_) pair_part_->histories_changed();
    mark_wall_candidates(p);
}

std::size_t DemSolver::contact_count() const {
    std::size_t count = 0;
    const std::vector<double>& xi = *spring_;
    const std::vector<double>& xi_y = *spring_y_;
    const std::vector<double>& xi_z = *spring_z_;
    for (std::size_t m = 0; m < xi.size(); ++m)
        count += xi[m] != 0.0 || (dimension_ == 3 && (xi_y[m] != 0.0 || xi_z[m] != 0.0));
    return count;
}

void DemSolver::begin_step(Particles& p) {
    stats_.rebuilds = 0;
    if (dimension_ == 3)
        uniform_ ? begin_step_of<true, 3>(p) : begin_step_of<false, 3>(p);
    else
        uniform_ ? begin_step_of<true, 2>(p) : begin_step_of<false, 2>(p);
}

template <bool kUniform, int kDim>
void DemSolver::begin_step_of(Particles& p) {
    const double h = 0.5 * dt_, inv_m = 1.0 / uniform_mass_, inv_i = 1.0 / uniform_inertia_;
    double* __restrict x = p.x.data();
    double* __restrict y = p.y.data();
    double* __restrict vx = p.vx.data();
    double* __restrict vy = p.vy.data();
    double* __restrict w = p.omega.data();
    const double* __restrict fx = p.fx.data();
    const double* __restrict fy = p.fy.data();
    const double* __restrict tq = p.torque.data();
    const double* __restrict mass = p.mass.data();
    const double* __restrict inertia = p.inertia.data();
    const double* __restrict x0 = x_built_.data();
    const double* __restrict y0 = y_built_.data();
    // 3-D slab
    double* __restrict z = p.z.data();
    double* __restrict vz = p.vz.data();
    double* __restrict wx = p.omega_x.data();
    double* __restrict wy = p.omega_y.data();
    const double* __restrict fz = p.fz.data();
    const double* __restrict tqx = p.torque_x.data();
    const double* __restrict tqy = p.torque_y.data();
    const double* __restrict z0 = z_built_.data();
    const double dt = dt_;
    const std::int32_t* first = thread_first_.data();
    const int parts = threads_;
    double worst = 0.0;  // largest squared displacement since the list was built
#pragma omp parallel num_threads(threads_) reduction(max : worst)
    for (int part = omp_get_thread_num(); part < parts; part += omp_get_num_threads()) {
        const std::size_t i0 = std::size_t(first[part]), i1 = std::size_t(first[part + 1]);
#pragma omp simd reduction(max : worst)
        for (std::size_t i = i0; i < i1; ++i) {
            if constexpr (kUniform) {
                vx[i] += h * fx[i] * inv_m;
                vy[i] += h * fy[i] * inv_m;
                w[i] += h * tq[i] * inv_i;
            } else {
                vx[i] += h * fx[i] / mass[i];
                vy[i] += h * fy[i] / mass[i];
                w[i] += h * tq[i] / inertia[i];
            }
            x[i] += dt * vx[i];
            y[i] += dt * vy[i];
            const double dx = x[i] - x0[i], dy = y[i] - y0[i];
            double moved2 = dx * dx + dy * dy;
            if constexpr (kDim == 3) {
                const double inv_mi = kUniform ? inv_m : 1.0 / mass[i], inv_ii = kUniform ? inv_i : 1.0 / inertia[i];
                vz[i] += h * fz[i] * inv_mi;
                wx[i] += h * tqx[i] * inv_ii;
                wy[i] += h * tqy[i] * inv_ii;
                z[i] += dt * vz[i];
                const double dz = z[i] - z0[i];
                moved2 += dz * dz;
            }
            worst = moved2 > worst ? moved2 : worst;
        }
    }
    // Growth narrows every gap by up to 2 grown_since_build_ (0 without growth: the plain skin / 2 test).
    const double reach = 0.5 * skin_ - grown_since_build_;
    if (grown_since_build_ == 0.0 ? worst > 0.25 * skin_ * skin_ : (reach <= 0.0 || worst > reach * reach)) rebuild(p);
}

namespace {

// The particle arrays and the per-pair outputs of the pair kernel.
struct PairArrays {
    const std::int32_t* __restrict row_of;
    const std::int32_t* __restrict partner;
    const double *__restrict x, *__restrict y, *__restrict vx, *__restrict vy, *__restrict w;
    const double *__restrict radius, *__restrict mass, *__restrict inertia;
    double* __restrict spring;
    double *__restrict fx, *__restrict fy, *__restrict ft, *__restrict roll;
    // 3-D slab: the third components (ft is the z component of n x F_t, spring its x component)
    const double *__restrict z, *__restrict vz, *__restrict wx, *__restrict wy;
    double *__restrict spring_y, *__restrict spring_z;
    double *__restrict fz, *__restrict tx, *__restrict ty, *__restrict roll_x, *__restrict roll_y;
    double* __restrict held;  // a law with history (JKR): 1 where the pair has touched and still holds, else 0
};
struct PairConstants {
    ContactCoefficients k;
    double dt;
    double stop_time;  // rolling: the least time a contact takes to stop its rolling (rolling_stop_steps dt)
    double radius, mass, inertia;  // of every particle, when the sizes are uniform
};

// The force of every pair m in [begin, end) of the half list on its row particle i (the normal part, then
// Eqs. A.6-A.7; contact_model.hpp); pairs not touching get zero force and lose their spring history.
// A law with a history (Normal::kHistory, JKR) keeps a pair that has touched in contact beyond zero overlap,
// while it holds (held[m] records it). Returns the largest overlap (m) for uniform sizes, else the largest
// overlap over the smaller diameter.
// Branch-free, so the loop vectorizes (gathers of the partner's state); see core/simd.hpp for the versions.
// The arrays come as separate restrict parameters (not through the struct), so that the compiler knows that
// the stores do not alias the loads and vectorizes the loop without a run-time overlap check (through the
// struct the loop ran scalar: 3x slower).
template <class Normal>
[[gnu::always_inline]] inline bool in_contact(bool overlapping, const double* __restrict held, std::size_t m,
                                              const ContactCoefficients& k, double overlap, double r_eff) {
    if constexpr (Normal::kHistory)
        return overlapping | ((held[m] != 0.0) & Normal::holds(k, overlap, r_eff));
    else
        return overlapping;
}

template <class Normal, bool kUniform, bool kRolling>
[[gnu::always_inline]] inline double pair_forces_2d(
    std::size_t begin, std::size_t end, const PairConstants& c, const std::int32_t* __restrict row_of,
    const std::int32_t* __restrict partner, const double* __restrict x, const double* __restrict y,
    const double* __restrict vx, const double* __restrict vy, const double* __restrict w,
    const double* __restrict radius, const double* __restrict mass, const double* __restrict inertia,
    double* __restrict spring, double* __restrict pfx, double* __restrict pfy, double* __restrict pft,
    double* __restrict proll, double* __restrict held) {
    const struct {
        const std::int32_t *row_of, *partner;
        const double *x, *y, *vx, *vy, *w, *radius, *mass, *inertia;
        double *spring, *fx, *fy, *ft, *roll;
    } a{row_of, partner, x, y, vx, vy, w, radius, mass, inertia, spring, pfx, pfy, pft, proll};
    const double dt = c.dt;
    double max_overlap = 0.0;
#pragma omp simd reduction(max : max_overlap)
    for (std::size_t m = begin; m < end; ++m) {
        const std::int32_t i = a.row_of[m], j = a.partner[m];
        const double dx = a.x[j] - a.x[i], dy = a.y[j] - a.y[i];
        const double d2 = dx * dx + dy * dy;
        const double ri = kUniform ? c.radius : a.radius[i], rj = kUniform ? c.radius : a.radius[j];
        const double contact = kUniform ? 2.0 * c.radius : ri + rj;
        const bool overlapping = d2 < contact * contact;
        const double d = std::sqrt(d2), inv_d = 1.0 / d;
        const double nx = dx * inv_d, ny = dy * inv_d;
        const double overlap = contact - d;
        const double dvx = a.vx[i] - a.vx[j], dvy = a.vy[i] - a.vy[j];
        const double v_n = dvx * nx + dvy * ny;
        const double v_t = kUniform ? -dvx * ny + dvy * nx + (a.w[i] + a.w[j]) * c.radius
                                    : -dvx * ny + dvy * nx + a.w[i] * ri + a.w[j] * rj;
        const double m_eff = kUniform ? 0.5 * c.mass : effective(a.mass[i], a.mass[j]);
        const double r_eff = kUniform ? 0.5 * c.radius : effective(ri, rj);
        const bool touching = in_contact<Normal>(overlapping, held, m, c.k, overlap, r_eff);
        if constexpr (Normal::kHistory) held[m] = touching ? 1.0 : 0.0;
        double xi = a.spring[m];
        const ContactForce f = contact_force<Normal>(c.k, overlap, v_n, v_t, xi, m_eff, r_eff, dt);
        // force on i: -f_n n + f_t t with t = (-ny, nx); torque r f_t on both particles (gather)
        a.spring[m] = touching ? xi : 0.0;
        a.fx[m] = touching ? -f.f_n * nx - f.f_t * ny : 0.0;
        a.fy[m] = touching ? -f.f_n * ny + f.f_t * nx : 0.0;
        a.ft[m] = touching ? f.f_t : 0.0;
        if constexpr (kRolling) {
            const double i_rel = kUniform ? 0.5 * c.inertia : effective(a.inertia[i], a.inertia[j]);
            const double t_roll =
                rolling_torque(a.w[i] - a.w[j], f.f_n, r_eff, c.k.rolling_friction, i_rel, c.stop_time);
            a.roll[m] = touching ? t_roll : 0.0;
        }
        const double o = touching ? (kUniform ? overlap : overlap / (2.0 * (ri < rj ? ri : rj))) : 0.0;
        max_overlap = o > max_overlap ? o : max_overlap;
    }
    return max_overlap;
}

// The same in a 3-D slab (contact_model.hpp's 3-D form): the spring is a vector, turned into the contact's
// tangent plane each step (its normal part dropped) before the Coulomb law; the torque on each particle is
// its radius times n x F_t.
template <class Normal, bool kUniform, bool kRolling>
[[gnu::always_inline]] inline double pair_forces_3d(
    std::size_t begin, std::size_t end, const PairConstants& c, const std::int32_t* __restrict row_of,
    const std::int32_t* __restrict partner, const double* __restrict x, const double* __restrict y,
    const double* __restrict z, const double* __restrict vx, const double* __restrict vy,
    const double* __restrict vz, const double* __restrict wx, const double* __restrict wy,
    const double* __restrict w, const double* __restrict radius, const double* __restrict mass,
    const double* __restrict inertia, double* __restrict spring, double* __restrict spring_y,
    double* __restrict spring_z, double* __restrict pfx, double* __restrict pfy, double* __restrict pfz,
    double* __restrict ptx, double* __restrict pty, double* __restrict pft, double* __restrict roll_x,
    double* __restrict roll_y, double* __restrict roll, double* __restrict held) {
    const struct {
        const std::int32_t *row_of, *partner;
        const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *w, *radius, *mass, *inertia;
        double *spring, *spring_y, *spring_z, *fx, *fy, *fz, *tx, *ty, *ft, *roll_x, *roll_y, *roll;
    } a{row_of, partner, x,  y,        z,        vx,  vy,  vz,  wx,  wy,  w,      radius, mass, inertia,
        spring, spring_y, spring_z, pfx, pfy, pfz, ptx, pty, pft, roll_x, roll_y, roll};
    const double dt = c.dt;
    double max_overlap = 0.0;
#pragma omp simd reduction(max : max_overlap)
    for (std::size_t m = begin; m < end; ++m) {
        const std::int32_t i = a.row_of[m], j = a.partner[m];
        const double dx = a.x[j] - a.x[i], dy = a.y[j] - a.y[i], dz = a.z[j] - a.z[i];
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double ri = kUniform ? c.radius : a.radius[i], rj = kUniform ? c.radius : a.radius[j];
        const double contact = kUniform ? 2.0 * c.radius : ri + rj;
        const bool overlapping = d2 < contact * contact;
        const double d = std::sqrt(d2), inv_d = 1.0 / d;
        const Vec3 n{dx * inv_d, dy * inv_d, dz * inv_d};
        const double overlap = contact - d;
        // the contact points' relative velocity: v_i - v_j + (r_i w_i + r_j w_j) x n
        const Vec3 ws{ri * a.wx[i] + rj * a.wx[j], ri * a.wy[i] + rj * a.wy[j], ri * a.w[i] + rj * a.w[j]};
        const Vec3 vr{a.vx[i] - a.vx[j] + ws.y * n.z - ws.z * n.y, a.vy[i] - a.vy[j] + ws.z * n.x - ws.x * n.z,
                      a.vz[i] - a.vz[j] + ws.x * n.y - ws.y * n.x};
        const double v_n = vr.x * n.x + vr.y * n.y + vr.z * n.z;
        const Vec3 v_t{vr.x - v_n * n.x, vr.y - v_n * n.y, vr.z - v_n * n.z};
        const double m_eff = kUniform ? 0.5 * c.mass : effective(a.mass[i], a.mass[j]);
        const double r_eff = kUniform ? 0.5 * c.radius : effective(ri, rj);
        const bool touching = in_contact<Normal>(overlapping, held, m, c.k, overlap, r_eff);
        if constexpr (Normal::kHistory) held[m] = touching ? 1.0 : 0.0;
        Vec3 xi{a.spring[m], a.spring_y[m], a.spring_z[m]};
        const double along = xi.x * n.x + xi.y * n.y + xi.z * n.z;
        xi = {xi.x - along * n.x, xi.y - along * n.y, xi.z - along * n.z};
        const ContactForce3 f = contact_force<Normal>(c.k, overlap, v_n, v_t, xi, m_eff, r_eff, dt);
        a.spring[m] = touching ? xi.x : 0.0;
        a.spring_y[m] = touching ? xi.y : 0.0;
        a.spring_z[m] = touching ? xi.z : 0.0;
        a.fx[m] = touching ? -f.f_n * n.x + f.f_t.x : 0.0;
        a.fy[m] = touching ? -f.f_n * n.y + f.f_t.y : 0.0;
        a.fz[m] = touching ? -f.f_n * n.z + f.f_t.z : 0.0;
        a.tx[m] = touching ? n.y * f.f_t.z - n.z * f.f_t.y : 0.0;
        a.ty[m] = touching ? n.z * f.f_t.x - n.x * f.f_t.z : 0.0;
        a.ft[m] = touching ? n.x * f.f_t.y - n.y * f.f_t.x : 0.0;
        if constexpr (kRolling) {
            const double i_rel = kUniform ? 0.5 * c.inertia : effective(a.inertia[i], a.inertia[j]);
            const Vec3 w_rel{a.wx[i] - a.wx[j], a.wy[i] - a.wy[j], a.w[i] - a.w[j]};
            const Vec3 t = rolling_torque(w_rel, n, f.f_n, r_eff, c.k.rolling_friction, i_rel, c.stop_time);
            a.roll_x[m] = touching ? t.x : 0.0;
            a.roll_y[m] = touching ? t.y : 0.0;
            a.roll[m] = touching ? t.z : 0.0;
        }
        const double o = touching ? (kUniform ? overlap : overlap / (2.0 * (ri < rj ? ri : rj))) : 0.0;
        max_overlap = o > max_overlap ? o : max_overlap;
    }
    return max_overlap;
}

// A 3-D particle's contact with a plane wall, a body of infinite radius and mass (contact_force<Normal>, as
// every contact): the wall's outward normal n is the axis kAxis with the sign kSign. Its spring lies in the
// wall's plane, stored as two components along the other two axes b < c (s1 along kFirstSign e_b, s2 along
// e_c). The contact point moves with v + r_i omega x n; with n along an axis, the products by n's zero
// components are left out (exact zeros: the result is the generic law's). Adds the wall's force and torque to
// f and t.
template <class Normal, bool kRolling, int kAxis, int kSign, int kFirstSign>
[[gnu::always_inline]] inline void slab_wall_contact(const ContactCoefficients& k, double overlap,
                                                     const Vec3& v, const Vec3& w, double r, double m,
                                                     double inertia, double dt, double stop_time, double& s1,
                                                     double& s2, Vec3& f, Vec3& t) {
    constexpr int b = kAxis == 0 ? 1 : 0, c = kAxis == 2 ? 1 : 2;
    // the components by a constant axis (no run-time choice of member: the structs stay in registers, and
    // the front and back walls' loop, slab_walls_3d, vectorizes)
    auto at = []<int kA>(const Vec3& u, std::integral_constant<int, kA>) __attribute__((always_inline)) {
        if constexpr (kA == 0) return u.x;
        else if constexpr (kA == 1) return u.y;
        else return u.z;
    };
    auto set = []<int kA>(Vec3& u, std::integral_constant<int, kA>, double value) __attribute__((always_inline)) {
        if constexpr (kA == 0) u.x = value;
        else if constexpr (kA == 1) u.y = value;
        else u.z = value;
    };
    constexpr std::integral_constant<int, kAxis> a_{};
    constexpr std::integral_constant<int, b> b_{};
    constexpr std::integral_constant<int, c> c_{};
    // (omega x n) along b and c: n = kSign e_a
    const double s = kSign;
    double wn_b, wn_c;
    if constexpr (kAxis == 0) wn_b = w.z * s, wn_c = -(w.y * s);       // (0, w_z, -w_y) s
    else if constexpr (kAxis == 1) wn_b = -(w.z * s), wn_c = w.x * s;  // (-w_z, 0, w_x) s
    else wn_b = w.y * s, wn_c = -(w.x * s);                            // (w_y, -w_x, 0) s
    const double v_n = at(v, a_) * s;
    Vec3 v_t{0.0, 0.0, 0.0}, xi{0.0, 0.0, 0.0};
    set(v_t, b_, at(v, b_) + r * wn_b);
    set(v_t, c_, at(v, c_) + r * wn_c);
    set(xi, b_, kFirstSign * s1);
    set(xi, c_, s2);
    // contact_force<Normal>'s two parts, without its aggregate result (which kept the loop of slab_walls_3d
    // from vectorizing)
    const NormalForce normal = Normal::evaluate(k, overlap, v_n, m, r);
    const Vec3 f_t = tangential_force(xi, v_t, normal.f_n, normal.k_t, normal.c_t, k.friction, dt);
    s1 = kFirstSign * at(xi, b_);
    s2 = at(xi, c_);
    // force -F_n n + F_t; torque r n x F_t
    set(f, a_, at(f, a_) - normal.f_n * s);
    set(f, b_, at(f, b_) + at(f_t, b_));
    set(f, c_, at(f, c_) + at(f_t, c_));
    if constexpr (kAxis == 0) t.y += r * -(s * f_t.z), t.z += r * (s * f_t.y);
    else if constexpr (kAxis == 1) t.x += r * (s * f_t.z), t.z += r * -(s * f_t.x);
    else t.x += r * -(s * f_t.y), t.y += r * (s * f_t.x);
    if constexpr (kRolling) {
        Vec3 n{0.0, 0.0, 0.0};
        set(n, a_, s);
        const Vec3 roll = rolling_torque(w, n, normal.f_n, r, k.rolling_friction, inertia, stop_time);
        t = {t.x + roll.x, t.y + roll.y, t.z + roll.z};
    }
}

// A 3-D particle's contact with the wall of a vertical cylinder of radius R (axis along y through (c, c) in
// x-z), a body of infinite mass: the particle's centre at radial distance rho touches it when rho + r > R,
// overlap rho + r - R, normal n = ((x - c) / rho, 0, (z - c) / rho) outward from the axis; the law is the
// plane walls' (Normal, the walls' restitution and friction). The spring lies in the wall's tangent plane,
// kept as its components along e_theta = n x e_y = (-n_z, 0, n_x) (s1) and e_y (s2): carried in the frame of
// the contact point, it turns with it about the axis as the particle moves round the wall, so its length
// (the stored elastic energy) is not changed by the motion along the wall, only by the tangential law. The
// contact point moves with v + r omega x n; force -F_n n + F_t, torque r n x F_t (n x e_theta = -e_y, n x e_y
// = e_theta). Adds them to f and t; returns the overlap (<= 0: not touching, s1 = s2 = 0, nothing added).
template <class Normal, bool kRolling>
[[gnu::always_inline]] inline double cylinder_wall_contact(const ContactCoefficients& k, double centre,
                                                           double radius, double x, double z, const Vec3& v,
                                                           const Vec3& w, double r, double m, double inertia,
                                                           double dt, double stop_time, double& s1, double& s2,
                                                           Vec3& f, Vec3& t) {
    const double dx = x - centre, dz = z - centre;
    const double rho = std::sqrt(dx * dx + dz * dz);
    const double overlap = rho + r - radius;
    if (!(overlap > 0.0) || !(rho > 0.0)) {
        s1 = s2 = 0.0;
        return overlap;
    }
    const double nx = dx / rho, nz = dz / rho;
    const double v_n = v.x * nx + v.z * nz;
    // (v + r omega x n) . e_theta = v . e_theta - r w_y; . e_y = v_y + r (w_z n_x - w_x n_z)
    const Vec3 v_t{-v.x * nz + v.z * nx - r * w.y, v.y + r * (w.z * nx - w.x * nz), 0.0};
    Vec3 xi{s1, s2, 0.0};
    const NormalForce normal = Normal::evaluate(k, overlap, v_n, m, r);
    const Vec3 f_t = tangential_force(xi, v_t, normal.f_n, normal.k_t, normal.c_t, k.friction, dt);
    s1 = xi.x, s2 = xi.y;
    // F_t = f_theta e_theta + f_y e_y
    f.x += -normal.f_n * nx - f_t.x * nz;
    f.y += f_t.y;
    f.z += -normal.f_n * nz + f_t.x * nx;
    // r n x F_t = r (f_y e_theta - f_theta e_y)
    t.x += r * -(f_t.y * nz);
    t.y += r * -f_t.x;
    t.z += r * (f_t.y * nx);
    if constexpr (kRolling) {
        const Vec3 roll = rolling_torque(w, Vec3{nx, 0.0, nz}, normal.f_n, r, k.rolling_friction, inertia, stop_time);
        t = {t.x + roll.x, t.y + roll.y, t.z + roll.z};
    }
    return overlap;
}

// The front and back walls of a 3-D slab for the particles [begin, end), then the gas force and the second
// half kick: the end of pass 2, after each particle's pair sums, gravity and side walls (left in fx.. and
// tqx..). Branch-free over every particle, so that the loop vectorizes: a particle away from both walls
// gets nothing added and its springs stay zero, as when only the particles flagged near a wall ran the law
// (an unflagged particle's springs are zero: it left contact, and its springs were cleared, before it could
// be more than r_i + skin from the wall at a rebuild). The same operations in the same order as the
// flagged scalar code, so the results are the same to the bit. Returns the largest overlap (m for uniform
// sizes, else over the particle's diameter).
struct SlabArrays {
    const double *__restrict z, *__restrict radius, *__restrict mass, *__restrict inertia;
    const double *__restrict gfx, *__restrict gfy, *__restrict gfz;
    double *__restrict vx, *__restrict vy, *__restrict vz, *__restrict wx, *__restrict wy, *__restrict w;
    double *__restrict fx, *__restrict fy, *__restrict fz, *__restrict tqx, *__restrict tqy, *__restrict tq;
    double *__restrict front_x, *__restrict front_y, *__restrict back_x, *__restrict back_y;
};
// One wall (z = 0: kSign = -1; z = depth: +1) of one particle, applied where it touches (overlap > 0).
template <class Normal, bool kRolling, int kSign>
[[gnu::always_inline]] inline double slab_wall_where_touching(const ContactCoefficients& k, double overlap,
                                                              const Vec3& v, const Vec3& w, double r,
                                                              double m, double inertia, double dt,
                                                              double stop_time, double& s1, double& s2,
                                                              Vec3& f, Vec3& t) {
    const bool touching = overlap > 0.0;
    double a = s1, b = s2;
    Vec3 f2 = f, t2 = t;
    slab_wall_contact<Normal, kRolling, 2, kSign, 1>(k, overlap, v, w, r, m, inertia, dt, stop_time, a, b, f2,
                                                     t2);
    s1 = touching ? a : 0.0;
    s2 = touching ? b : 0.0;
    f = {touching ? f2.x : f.x, touching ? f2.y : f.y, touching ? f2.z : f.z};
    t = {touching ? t2.x : t.x, touching ? t2.y : t.y, touching ? t2.z : t.z};
    return touching ? overlap : 0.0;
}
template <class Normal, bool kUniform, bool kRolling, bool kGas, bool kKick, bool kSlab>
[[gnu::always_inline]] inline double slab_walls_3d(
    std::size_t begin, std::size_t end, const PairConstants& c, double depth, const double* __restrict z,
    const double* __restrict radius, const double* __restrict mass, const double* __restrict inertia,
    const double* __restrict gfx, const double* __restrict gfy, const double* __restrict gfz, double* __restrict vx,
    double* __restrict vy, double* __restrict vz, double* __restrict wx, double* __restrict wy, double* __restrict w,
    double* __restrict fx, double* __restrict fy, double* __restrict fz, double* __restrict tqx,
    double* __restrict tqy, double* __restrict tq, double* __restrict front_x, double* __restrict front_y,
    double* __restrict back_x, double* __restrict back_y) {
    const double h = 0.5 * c.dt, inv_m = 1.0 / c.mass, inv_i = 1.0 / c.inertia;
    double max_overlap = 0.0;
#pragma omp simd reduction(max : max_overlap)
    for (std::size_t i = begin; i < end; ++i) {
        const double ri = kUniform ? c.radius : radius[i];
        const double mi = kUniform ? c.mass : mass[i], ii = kUniform ? c.inertia : inertia[i];
        Vec3 f{fx[i], fy[i], fz[i]}, t{tqx[i], tqy[i], tq[i]};
        const Vec3 v{vx[i], vy[i], vz[i]}, wi{wx[i], wy[i], w[i]};
        if constexpr (kSlab) {  // (a cylinder has no front and back walls: its round wall is in gather_3d)
            const double front = slab_wall_where_touching<Normal, kRolling, -1>(
                c.k, ri - z[i], v, wi, ri, mi, ii, c.dt, c.stop_time, front_x[i], front_y[i], f, t);
            const double back = slab_wall_where_touching<Normal, kRolling, 1>(
                c.k, z[i] + ri - depth, v, wi, ri, mi, ii, c.dt, c.stop_time, back_x[i], back_y[i], f, t);
            const double o = front > back ? front : back;
            const double ratio = kUniform ? o : o / (2.0 * ri);
            max_overlap = ratio > max_overlap ? ratio : max_overlap;
        }
        if constexpr (kGas) f = {f.x + gfx[i], f.y + gfy[i], f.z + gfz[i]};
        fx[i] = f.x, fy[i] = f.y, fz[i] = f.z;
        tqx[i] = t.x, tqy[i] = t.y, tq[i] = t.z;
        if constexpr (kKick) {
            const double inv_mi = kUniform ? inv_m : 1.0 / mi, inv_ii = kUniform ? inv_i : 1.0 / ii;
            vx[i] += h * f.x * inv_mi, vy[i] += h * f.y * inv_mi, vz[i] += h * f.z * inv_mi;
            wx[i] += h * t.x * inv_ii, wy[i] += h * t.y * inv_ii, w[i] += h * t.z * inv_ii;
        }
    }
    return max_overlap;
}
template <class Normal, bool kUniform, bool kRolling, bool kSlab>
[[gnu::always_inline]] inline double slab_walls_body(std::size_t begin, std::size_t end, const PairConstants& c,
                                                     double depth, const SlabArrays& a, bool gas, bool kick) {
    auto run = [&]<bool kGas, bool kKick>() __attribute__((always_inline)) {
        return slab_walls_3d<Normal, kUniform, kRolling, kGas, kKick, kSlab>(
            begin, end, c, depth, a.z, a.radius, a.mass, a.inertia, a.gfx, a.gfy, a.gfz, a.vx, a.vy, a.vz, a.wx, a.wy,
            a.w, a.fx, a.fy, a.fz, a.tqx, a.tqy, a.tq, a.front_x, a.front_y, a.back_x, a.back_y);
    };
    return gas ? (kick ? run.template operator()<true, true>() : run.template operator()<true, false>())
               : (kick ? run.template operator()<false, true>() : run.template operator()<false, false>());
}

// The kernels' arrays unpacked into restrict parameters.
template <class Normal, bool kUniform, bool kRolling>
[[gnu::always_inline]] inline double pair_forces_body(std::size_t begin, std::size_t end, const PairConstants& c,
                                                      const PairArrays& a) {
    return pair_forces_2d<Normal, kUniform, kRolling>(begin, end, c, a.row_of, a.partner, a.x, a.y, a.vx, a.vy, a.w,
                                                      a.radius, a.mass, a.inertia, a.spring, a.fx, a.fy, a.ft, a.roll,
                                                      a.held);
}
template <class Normal, bool kUniform, bool kRolling>
[[gnu::always_inline]] inline double pair_forces_body_3d(std::size_t begin, std::size_t end, const PairConstants& c,
                                                         const PairArrays& a) {
    return pair_forces_3d<Normal, kUniform, kRolling>(
        begin, end, c, a.row_of, a.partner, a.x, a.y, a.z, a.vx, a.vy, a.vz, a.wx, a.wy, a.w, a.radius, a.mass,
        a.inertia, a.spring, a.spring_y, a.spring_z, a.fx, a.fy, a.fz, a.tx, a.ty, a.ft, a.roll_x, a.roll_y, a.roll,
        a.held);
}

using PairKernel = double (*)(std::size_t, std::size_t, const PairConstants&, const PairArrays&);

// One SIMD-cloned function per composition: GCC's target_clones applies to each instantiation of a function
// template (three versions and a resolver each), so the compositions are the template's arguments and every
// normal law of NormalLaws gets its kernels without a row written here.
template <class Normal, bool kUniform, bool kRolling, int kDim>
HOTBED_SIMD_CLONES double pair_kernel(std::size_t begin, std::size_t end, const PairConstants& c, const PairArrays& a) {
    if constexpr (kDim == 3)
        return pair_forces_body_3d<Normal, kUniform, kRolling>(begin, end, c, a);
    else
        return pair_forces_body<Normal, kUniform, kRolling>(begin, end, c, a);
}

// c: the front and back walls' coefficients (c.k), the step and the uniform sizes; depth: the slab's, m
using SlabWallKernel = double (*)(std::size_t, std::size_t, const PairConstants&, double, const SlabArrays&, bool,
                                  bool);
// instantiated for the walls' laws (Normal::WallLaw: linear and Hertz); kSlab false: a cylinder's (the gas
// force and the kick only)
template <class Normal, bool kUniform, bool kRolling, bool kSlab>
HOTBED_SIMD_CLONES double slab_wall_kernel(std::size_t begin, std::size_t end, const PairConstants& c, double depth,
                                           const SlabArrays& a, bool gas, bool kick) {
    return slab_walls_body<Normal, kUniform, kRolling, kSlab>(begin, end, c, depth, a, gas, kick);
}

}  // namespace

// forces_of's arrays and constants (the same for every composition), read by its steps
struct DemSolver::ForceArrays {
    const std::int32_t* first;  // the particles of each thread part (thread_first_)
    int parts;
    double dt, stop_time, width, height, h, inv_m, inv_i, uniform_weight, g, depth;
    PairConstants constants, slab_constants;  // the pairs' and the front and back walls'
    ContactCoefficients wall_k;
    bool gas;
    const double *__restrict x, *__restrict y;
    double *__restrict vx, *__restrict vy, *__restrict w, *__restrict fx, *__restrict fy, *__restrict tq;
    const double *__restrict radius, *__restrict mass, *__restrict inertia, *__restrict gfx, *__restrict gfy;
    const std::int32_t *__restrict row, *__restrict col, *__restrict col_pair;
    const std::uint8_t* __restrict near_wall;
    double *pfx, *pfy, *pft, *proll;  // written by pass 1, read by pass 2
    // 3-D slab
    const double* __restrict z;
    double *__restrict vz, *__restrict wx, *__restrict wy, *__restrict fz, *__restrict tqx, *__restrict tqy;
    const double* __restrict gfz;
    double *pfz, *ptx, *pty, *prollx, *prolly;
    SlabArrays slab_arrays;
    PairArrays arrays;
};

[[gnu::always_inline]] inline DemSolver::ForceArrays DemSolver::force_arrays(Particles& p) {
    const std::int32_t* first = thread_first_.data();
    const int parts = threads_;
    const double dt = dt_, stop_time = rolling_stop_time_;
    const double width = box_.width, height = box_.height;
    const double h = 0.5 * dt_, inv_m = 1.0 / uniform_mass_, inv_i = 1.0 / uniform_inertia_;
    const double uniform_weight = uniform_mass_ * gravity_;
    const double g = gravity_;
    const PairConstants constants{model_.pair, dt, stop_time, uniform_radius_, uniform_mass_,
                                  uniform_inertia_};
    const ContactCoefficients wall_k = model_.wall;
    const bool gas = add_gas_force_;
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    double* __restrict vx = p.vx.data();
    double* __restrict vy = p.vy.data();
    double* __restrict w = p.omega.data();
    double* __restrict fx = p.fx.data();
    double* __restrict fy = p.fy.data();
    double* __restrict tq = p.torque.data();
    const double* __restrict radius = p.radius.data();
    const double* __restrict mass = p.mass.data();
    const double* __restrict inertia = p.inertia.data();
    const double* __restrict gfx = p.gas_fx.data();
    const double* __restrict gfy = p.gas_fy.data();
    const std::int32_t* __restrict row = row_start_.data();
    const std::int32_t* __restrict col = col_start_.data();
    const std::int32_t* __restrict col_pair = col_pair_.data();
    const std::uint8_t* __restrict near_wall = near_wall_.data();
    double* pfx = pair_fx_.data();  // written by pass 1, read by pass 2
    double* pfy = pair_fy_.data();
    double* pft = pair_ft_.data();
    double* proll = pair_roll_.data();
    // 3-D slab
    const double* __restrict z = p.z.data();
    double* __restrict vz = p.vz.data();
    double* __restrict wx = p.omega_x.data();
    double* __restrict wy = p.omega_y.data();
    double* __restrict fz = p.fz.data();
    double* __restrict tqx = p.torque_x.data();
    double* __restrict tqy = p.torque_y.data();
    const double* __restrict gfz = p.gas_fz.data();
    double* pfz = pair_fz_.data();
    double* ptx = pair_tx_.data();
    double* pty = pair_ty_.data();
    double* prollx = pair_roll_x_.data();
    double* prolly = pair_roll_y_.data();
    const PairConstants slab_constants{model_.front_back, dt, stop_time, uniform_radius_, uniform_mass_,
                                       uniform_inertia_};
    const double depth = box_.depth;
    const SlabArrays slab_arrays{z, radius, mass, inertia, gfx, gfy, gfz, vx, vy, vz, wx, wy, w, fx, fy, fz, tqx, tqy,
                                 tq, p.front_spring_x.data(), p.front_spring_y.data(), p.back_spring_x.data(),
                                 p.back_spring_y.data()};
    const PairArrays arrays{pair_row_.data(), partner_.data(), x, y, vx, vy, w, radius, mass, inertia,
                            spring_->data(), pfx, pfy, pft, proll, z, vz, wx, wy, spring_y_->data(), spring_z_->data(),
                            pfz, ptx, pty, prollx, prolly, held_ ? held_->data() : nullptr};
    // in ForceArrays' order
    return {first, parts, dt, stop_time, width, height, h, inv_m, inv_i, uniform_weight, g, depth,
            constants, slab_constants, wall_k, gas, x, y, vx, vy, w, fx, fy, tq, radius, mass, inertia,
            gfx, gfy, row, col, col_pair, near_wall, pfx, pfy, pft, proll, z, vz, wx, wy, fz, tqx, tqy,
            gfz, pfz, ptx, pty, prollx, prolly, slab_arrays, arrays};
}

PairStep DemSolver::pair_step() const {
    const auto data = [](const std::vector<double>& a) { return a.empty() ? nullptr : const_cast<double*>(a.data()); };
    const bool slab = dimension_ == 3;
    return {pair_row_.data(), partner_.data(),
            data(pair_fx_), data(pair_fy_), data(pair_ft_), data(pair_roll_),
            slab ? data(pair_fz_) : nullptr, slab ? data(pair_tx_) : nullptr, slab ? data(pair_ty_) : nullptr,
            slab ? data(pair_roll_x_) : nullptr, slab ? data(pair_roll_y_) : nullptr,
            data(*spring_), slab ? data(*spring_y_) : nullptr, slab ? data(*spring_z_) : nullptr,
            &model_, dt_, dimension_, uniform_, uniform_radius_, uniform_mass_, uniform_inertia_};
}

// Pass 1: the pairs of the thread's rows.
// With a pair part (dem/pair_part.hpp) acting this step, it sees the same pairs before and after the kernel.
template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
[[gnu::always_inline]] inline void DemSolver::pair_pass(Particles& p, const ForceArrays& a, int me, int team,
                                                        double& max_overlap) {
    constexpr PairKernel kernel = &pair_kernel<Normal, kUniform, kRolling, kDim == kCylinderDim ? 3 : kDim>;
    const std::int32_t* first = a.first;
    const int parts = a.parts;
    const std::int32_t* __restrict row = a.row;
    const PairConstants& constants = a.constants;
    const PairArrays& arrays = a.arrays;
    for (int part = me; part < parts; part += team) {
        const std::size_t begin = std::size_t(row[first[part]]), end = std::size_t(row[first[part + 1]]);
        if constexpr (kPart) pair_part_->before_kernel(p, pair_step_, begin, end, part);
        max_overlap = std::max(max_overlap, kernel(begin, end, constants, arrays));
        if constexpr (kPart) pair_part_->after_kernel(p, pair_step_, begin, end, part);
    }
}

// 3-D: one particle's pair sums (its row of the half list, then the pairs where it is the partner),
// gravity and the side walls (the same model, a wall of infinite radius and mass), into fx.. and
// tqx..; slab_walls_3d then adds the front and back walls, the gas force and the kick
template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
[[gnu::always_inline]] inline void DemSolver::gather_3d(Particles& p, const ForceArrays& a, std::size_t i,
                                                        double& max_overlap) {
    using WallLaw = typename Normal::WallLaw;  // the particle-wall contacts' law
    constexpr int kSideWalls = (1 << kWallLeft) | (1 << kWallRight) | (1 << kWallBottom) | (1 << kWallTop);
    const double dt = a.dt, stop_time = a.stop_time, width = a.width, height = a.height, g = a.g;
    const ContactCoefficients& wall_k = a.wall_k;
    const double *__restrict x = a.x, *__restrict y = a.y;
    const double *__restrict vx = a.vx, *__restrict vy = a.vy, *__restrict vz = a.vz;
    const double *__restrict wx = a.wx, *__restrict wy = a.wy, *__restrict w = a.w;
    const double *__restrict radius = a.radius, *__restrict mass = a.mass, *__restrict inertia = a.inertia;
    double *__restrict fx = a.fx, *__restrict fy = a.fy, *__restrict fz = a.fz;
    double *__restrict tqx = a.tqx, *__restrict tqy = a.tqy, *__restrict tq = a.tq;
    const std::int32_t *__restrict row = a.row, *__restrict col = a.col, *__restrict col_pair = a.col_pair;
    const std::uint8_t* __restrict near_wall = a.near_wall;
    const double *pfx = a.pfx, *pfy = a.pfy, *pfz = a.pfz, *ptx = a.ptx, *pty = a.pty, *pft = a.pft;
    const double *prollx = a.prollx, *prolly = a.prolly, *proll = a.proll;
    const double ri = kUniform ? uniform_radius_ : radius[i];
    double f_x = 0.0, f_y = 0.0, f_z = 0.0, t_x = 0.0, t_y = 0.0, t_z = 0.0;  // force, torque / r_i
    double r_x = 0.0, r_y = 0.0, r_z = 0.0;  // rolling torque
    for (std::int32_t m = row[i]; m < row[i + 1]; ++m) {
        f_x += pfx[m], f_y += pfy[m], f_z += pfz[m];
        t_x += ptx[m], t_y += pty[m], t_z += pft[m];
        if constexpr (kRolling || kPart) r_x += prollx[m], r_y += prolly[m], r_z += proll[m];
    }
    for (std::int32_t q = col[i]; q < col[i + 1]; ++q) {
        const std::int32_t m = col_pair[q];
        f_x -= pfx[m], f_y -= pfy[m], f_z -= pfz[m];
        t_x += ptx[m], t_y += pty[m], t_z += pft[m];
        if constexpr (kRolling || kPart) r_x -= prollx[m], r_y -= prolly[m], r_z -= proll[m];
    }
    Vec3 f{f_x, f_y, f_z}, t{ri * t_x + r_x, ri * t_y + r_y, ri * t_z + r_z};  // t: the torque, N m
    const double mi = kUniform ? uniform_mass_ : mass[i], ii = kUniform ? uniform_inertia_ : inertia[i];
    f.y -= mi * g;
    if (near_wall[i] & kSideWalls) {
        const Vec3 v{vx[i], vy[i], vz[i]}, wi{wx[i], wy[i], w[i]};
        // walls 0-3: the spring along the 2-D tangent t = (-n_y, n_x, 0) and along z
        auto wall = [&]<int kAxis, int kSign, int kFirstSign>(int which, double overlap, double* s1, double* s2,
                                                             const ContactCoefficients& k)
                        __attribute__((always_inline)) {
            if (!(near_wall[i] & (1 << which))) return;
            if (overlap <= 0.0) {
                s1[i] = s2[i] = 0.0;
                return;
            }
            max_overlap = std::max(max_overlap, kUniform ? overlap : overlap / (2.0 * ri));
            slab_wall_contact<WallLaw, kRolling, kAxis, kSign, kFirstSign>(
                k, overlap, v, wi, ri, mi, ii, dt, stop_time, s1[i], s2[i], f, t);
        };
        if constexpr (kDim == kCylinderDim) {  // the round wall in place of the four vertical walls
            if (near_wall[i] & (1 << kWallLeft)) {
                const double overlap = cylinder_wall_contact<WallLaw, kRolling>(
                    wall_k, 0.5 * width, 0.5 * width, x[i], a.z[i], v, wi, ri, mi, ii, dt, stop_time,
                    p.wall_spring[kWallLeft][i], p.wall_spring_z[kWallLeft][i], f, t);
                if (overlap > 0.0) max_overlap = std::max(max_overlap, kUniform ? overlap : overlap / (2.0 * ri));
            }
        } else {
            wall.template operator()<0, -1, -1>(kWallLeft, ri - x[i], p.wall_spring[kWallLeft].data(),
                                                p.wall_spring_z[kWallLeft].data(), wall_k);
            wall.template operator()<0, 1, 1>(kWallRight, x[i] + ri - width, p.wall_spring[kWallRight].data(),
                                              p.wall_spring_z[kWallRight].data(), wall_k);
        }
        wall.template operator()<1, -1, 1>(kWallBottom, ri - y[i], p.wall_spring[kWallBottom].data(),
                                           p.wall_spring_z[kWallBottom].data(), wall_k);
        wall.template operator()<1, 1, -1>(kWallTop, y[i] + ri - height, p.wall_spring[kWallTop].data(),
                                           p.wall_spring_z[kWallTop].data(), wall_k);
    }
    fx[i] = f.x, fy[i] = f.y, fz[i] = f.z;
    tqx[i] = t.x, tqy[i] = t.y, tq[i] = t.z;
}

// 3-D: the particles [lo, hi) finished, in chunks: the sums per particle (scalar), then the front and
// back walls, the gas force and the kick over the chunk (vectorized). Out of line, as the compiler kept it
// when it was a lambda of forces_of (the code of the 3-D kernels unchanged by the split).
template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
[[gnu::noinline]] void DemSolver::finish_3d(Particles& p, const ForceArrays& a, std::size_t lo, std::size_t hi, bool kick,
                          double& max_overlap) {
    constexpr SlabWallKernel slab_kernel =
        &slab_wall_kernel<typename Normal::WallLaw, kUniform, kRolling, kDim != kCylinderDim>;
    constexpr std::size_t kSlabChunk = 256;  // particles: 2 KiB of each of the 24 arrays slab_walls_3d touches
    const PairConstants& slab_constants = a.slab_constants;
    const double depth = a.depth;
    const SlabArrays& slab_arrays = a.slab_arrays;
    const bool gas = a.gas;
    for (std::size_t c0 = lo; c0 < hi; c0 += kSlabChunk) {
        const std::size_t c1 = std::min(c0 + kSlabChunk, hi);
        for (std::size_t i = c0; i < c1; ++i)
            gather_3d<Normal, kUniform, kRolling, kDim, kPart>(p, a, i, max_overlap);
        max_overlap =
            std::max(max_overlap, slab_kernel(c0, c1, slab_constants, depth, slab_arrays, gas, kick));
    }
}

// 2-D: the walls of particle i (the same model, a wall of infinite radius and mass) added to its force
// fxi, fyi and torque tqi
template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
[[gnu::always_inline]] inline void DemSolver::side_walls_2d(Particles& p, const ForceArrays& a, std::size_t i,
                                                            double ri, double& fxi, double& fyi, double& tqi,
                                                            double& max_overlap) {
    using WallLaw = typename Normal::WallLaw;  // the particle-wall contacts' law
    const double dt = a.dt, stop_time = a.stop_time, width = a.width, height = a.height;
    const ContactCoefficients& wall_k = a.wall_k;
    const double *__restrict x = a.x, *__restrict y = a.y, *__restrict vx = a.vx, *__restrict vy = a.vy;
    const double *__restrict w = a.w, *__restrict mass = a.mass, *__restrict inertia = a.inertia;
    const std::uint8_t* __restrict near_wall = a.near_wall;
    const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], wi = w[i];
    const double mi = kUniform ? uniform_mass_ : mass[i];
    auto wall = [&](int which, double overlap, double nx, double ny) {
        if (!(near_wall[i] & (1 << which))) return;
        double& xi_t = p.wall_spring[which][i];
        if (overlap <= 0.0) {
            xi_t = 0.0;
            return;
        }
        max_overlap = std::max(max_overlap, kUniform ? overlap : overlap / (2.0 * ri));
        const double v_n = vxi * nx + vyi * ny;
        const double v_t = -vxi * ny + vyi * nx + wi * ri;
        const ContactForce f = contact_force<WallLaw>(wall_k, overlap, v_n, v_t, xi_t, mi, ri, dt);
        fxi += -f.f_n * nx - f.f_t * ny;
        fyi += -f.f_n * ny + f.f_t * nx;
        tqi += ri * f.f_t;
        if constexpr (kRolling)
            tqi += rolling_torque(wi, f.f_n, ri, wall_k.rolling_friction,
                                  kUniform ? uniform_inertia_ : inertia[i], stop_time);
    };
    wall(kWallLeft, ri - xi, -1.0, 0.0);
    wall(kWallRight, xi + ri - width, 1.0, 0.0);
    wall(kWallBottom, ri - yi, 0.0, -1.0);
    wall(kWallTop, yi + ri - height, 0.0, 1.0);
}

// 2-D pass 2 over the thread's parts: each particle sums its pairs in a fixed order, then walls, gravity,
// the gas force, and the second half kick.
template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
[[gnu::always_inline]] inline void DemSolver::finish_2d(Particles& p, const ForceArrays& a, int me, int team,
                                                        bool kick, double& max_overlap) {
    const std::int32_t* first = a.first;
    const int parts = a.parts;
    const double uniform_weight = a.uniform_weight, g = a.g, h = a.h, inv_m = a.inv_m, inv_i = a.inv_i;
    const bool gas = a.gas;
    double *__restrict vx = a.vx, *__restrict vy = a.vy, *__restrict w = a.w;
    double *__restrict fx = a.fx, *__restrict fy = a.fy, *__restrict tq = a.tq;
    const double *__restrict radius = a.radius, *__restrict mass = a.mass, *__restrict inertia = a.inertia;
    const double *__restrict gfx = a.gfx, *__restrict gfy = a.gfy;
    const std::int32_t *__restrict row = a.row, *__restrict col = a.col, *__restrict col_pair = a.col_pair;
    const std::uint8_t* __restrict near_wall = a.near_wall;
    const double *pfx = a.pfx, *pfy = a.pfy, *pft = a.pft, *proll = a.proll;
    for (int part = me; part < parts; part += team)
        for (std::size_t i = std::size_t(first[part]); i < std::size_t(first[part + 1]); ++i) {
            const double ri = kUniform ? uniform_radius_ : radius[i];
            double fxi = 0.0, fyi = 0.0, tqi = 0.0;
            for (std::int32_t m = row[i]; m < row[i + 1]; ++m) {
                fxi += pfx[m];
                fyi += pfy[m];
                tqi += ri * pft[m];
                if constexpr (kRolling || kPart) tqi += proll[m];  // a pair part's moments too
            }
            for (std::int32_t q = col[i]; q < col[i + 1]; ++q) {
                const std::int32_t m = col_pair[q];
                fxi -= pfx[m];
                fyi -= pfy[m];
                tqi += ri * pft[m];
                if constexpr (kRolling || kPart) tqi -= proll[m];
            }
            fyi -= kUniform ? uniform_weight : mass[i] * g;
            if (near_wall[i])
                side_walls_2d<Normal, kUniform, kRolling, kDim, kPart>(p, a, i, ri, fxi, fyi, tqi,
                                                                         max_overlap);
            if (gas) {
                fxi += gfx[i];
                fyi += gfy[i];
            }
            fx[i] = fxi;
            fy[i] = fyi;
            tq[i] = tqi;
            if (kick) {
                if constexpr (kUniform) {
                    vx[i] += h * fxi * inv_m;
                    vy[i] += h * fyi * inv_m;
                    w[i] += h * tqi * inv_i;
                } else {
                    vx[i] += h * fxi / mass[i];
                    vy[i] += h * fyi / mass[i];
                    w[i] += h * tqi / inertia[i];
                }
            }
        }
}

// The contacts, walls, gravity, the gas force and (kick) the second half kick of the composition, in one
// parallel region: pass 1 over the pairs, a barrier, pass 2 over the particles.
template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
void DemSolver::forces_of(Particles& p, bool kick) {
    const ForceArrays a = force_arrays(p);
    const std::int32_t* first = a.first;
    const std::int32_t* __restrict row = a.row;
    const int parts = threads_;
    double max_overlap = 0.0;  // m for uniform sizes, else over the smaller diameter

#pragma omp parallel num_threads(threads_) reduction(max : max_overlap)
    {
        // The same share of the particles for every thread in every pass (balance_threads), so that what a
        // thread writes in one pass it reads in the next from its own cache. Each pair's and particle's
        // result does not depend on the split.
        const int team = omp_get_num_threads(), me = omp_get_thread_num();
        const double start = omp_get_wtime();
        pair_pass<Normal, kUniform, kRolling, kDim, kPart>(p, a, me, team, max_overlap);
        const double pass1_end = omp_get_wtime();
#pragma omp barrier
        const double pass2_start = omp_get_wtime();
        // Pass 2: each particle sums its pairs in a fixed order, then walls (the same model, a wall of
        // infinite radius and mass), gravity, the gas force, and the second half kick.
        if constexpr (kDim == 3 || kDim == kCylinderDim)
            for (int part = me; part < parts; part += team)
                finish_3d<Normal, kUniform, kRolling, kDim, kPart>(
                    p, a, std::size_t(first[part]), std::size_t(first[part + 1]), kick, max_overlap);
        else
            finish_2d<Normal, kUniform, kRolling, kDim, kPart>(p, a, me, team, kick, max_overlap);
        if (team == parts) {  // the speed of this thread on its part (balance_threads)
            ThreadSpeed& s = speed_[std::size_t(me)];
            s.busy += (pass1_end - start) + (omp_get_wtime() - pass2_start);  // not the wait between
            s.work += double(first[me + 1] - first[me]) + double(row[first[me + 1]] - row[first[me]]);
        }
    }
    stats_.max_overlap_ratio = kUniform ? max_overlap / (2.0 * uniform_radius_) : max_overlap;
}

}  // namespace hotbed
