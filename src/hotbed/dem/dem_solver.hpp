#pragma once
// The particle phase's step: neighbour list (cell list + Verlet skin), contact forces, walls, gravity, and
// velocity-Verlet integration of translation and rotation (Eqs. A.3-A.4).
//
// Neighbour search. Particles are binned into square cells no smaller than the list cutoff 2 r_max + skin
// (r_max the largest particle) and sorted by cell (row by row, y-major), so neighbours sit together in
// memory and each thread's contiguous range of particles is a horizontal strip of the bed. A half list
// (partners j > i closer than r_i + r_j + skin) with the histories of each pair (the tangential spring and
// the rows other parts add: the pair field table, dem/pair_fields.hpp) is kept until some particle has moved
// more than skin/2; then the particles are re-sorted, the list rebuilt and every pair's histories carried
// over.
//
// The contact model (dem/contact_model.hpp) is a composition of parts; initialise() picks the kernel of
// the composition (normal part x sizes x rolling) once, so the pair loop has no branch on the model. When
// every particle has the same radius and mass (the paper's beds) the kernels take them as constants, which
// keeps the paper's cases as fast as before and bit-identical to the equal-sphere code.
//
// Threads, and determinism. Each pair's force is computed once (Newton's third law) and stored per pair,
// in one flat loop over the pairs that the compiler vectorizes (branch-free contact law, SIMD versions
// chosen at load time, core/simd.hpp); a second pass gives every particle the sum of its pairs' forces in a
// fixed order (its own row of the half list, then the pairs where it is the partner, through a transposed
// index). Nothing is written by two threads and the summation order does not depend on the number of
// threads: results are bit-identical for 1, 2 or N threads.
//
// Walls. Only particles that were within r_i + skin of a wall when the list was built can touch it before
// the next rebuild (none moves more than skin/2 in between); they are flagged at the rebuild, and the
// others skip the wall law. A 3-D cylinder (Box::cylinder) is its own kernel (kDim = kCylinderDim): its
// round wall replaces the four vertical walls, so the box kernels are the same code as without it.
//
// One step touches every particle array three times: begin_step (half kick, drift and the displacement
// check in one pass), the pair loop, and finish_step (gather, walls, gravity, the gas force if set, and the
// second half kick in one pass; in 3-D in chunks, the front and back walls, the gas force and the kick as
// one vectorized loop over each chunk).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/pair_fields.hpp"
#include "hotbed/dem/pair_part.hpp"
#include "hotbed/dem/particles.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

struct Box {
    double width = 0;   // m, walls at x = 0 and x = width
    double height = 0;  // m, bottom plate at y = 0, top at y = height
    double depth = 0;   // m, a 3-D slab's front (z = 0) and back (z = depth) walls; unused in 2-D
    // 3-D only: a vertical cylinder of diameter `width` (= depth), axis along y at x = z = width / 2, in place
    // of the side, front and back walls (its wall's contacts take wall_spring[kWallLeft] and
    // wall_spring_z[kWallLeft], and the near-wall bit kWallLeft)
    bool cylinder = false;
};

struct DemStepStats {
    double max_overlap_ratio = 0;  // largest overlap this step over the smaller diameter (pairs and walls)
    int rebuilds = 0;              // neighbour-list rebuilds this step (0 or 1)
};

// A pair field's values, empty when its row does not exist (its part is off).
inline std::span<const double> row_values(const std::vector<double>* row) {
    return row ? std::span<const double>(*row) : std::span<const double>();
}

// The kernels' dimension argument for a 3-D bed in a cylinder (the pair loop is the 3-D one).
inline constexpr int kCylinderDim = 4;

class DemSolver {
public:
    // skin: Verlet skin, m (the list keeps pairs closer than r_i + r_j + skin).
    DemSolver(const ContactModel& model, const Box& box, double dt, double gravity, double skin, int threads = 0);
    DemSolver(const DemSolver&) = delete;  // its rows point into its own pair field table
    DemSolver& operator=(const DemSolver&) = delete;

    // Prepare the cells and the list for these particles (sorts them) and choose the kernel for their
    // sizes. Call once before stepping and after any external change of positions or sizes.
    void initialise(Particles& p);

    // Particle sizes changed in place between steps (growth, chem/growth.hpp): `grown` (m) is the largest
    // radius increase since the last call. The kernel is chosen again for the new sizes and masses; the
    // next begin_step rebuilds the list when the displacement plus the growth since the list was built
    // could close a pair's skin (moved + grown > skin / 2: two particles each approach by both); the cells
    // are widened (with 10 % room) when 2 r_max + skin outgrows them. Throws hotbed::Error when a particle
    // of a 3-D slab outgrows its depth.
    void sizes_changed(Particles& p, double grown);
    double growth_since_build() const { return grown_since_build_; }
    // Particles were withdrawn and fed between steps (continuous operation, dem/particle_exchange.hpp):
    // from[k] is the index particle k had before the change, ascending over the kept ones, or -1 for a new
    // particle. The list is rebuilt now (every row of the pair field table carried over for the pairs of kept
    // particles; a withdrawn particle's pairs, its sintering bonds among them, go; new particles start
    // without any), the kernel chosen again and the cells widened if needed. Throws hotbed::Error when a
    // particle is thicker than a slab. Allocates only when the bed outgrows its largest size so far.
    void particles_replaced(Particles& p, std::span<const std::int32_t> from);

    // First half of velocity Verlet: half kick with the stored forces, drift; rebuild the list if needed
    // (which may reorder the particles). After this, positions are at the new time.
    void begin_step(Particles& p);
    // Forces at the new positions: contacts, walls, gravity, and the gas force p.gas_fx, p.gas_fy if
    // add_gas_force(true) (overwrites fx, fy, torque).
    void compute_forces(Particles& p) { forces(p, false); }
    // compute_forces and the second half kick (with those forces) in one pass over the particles.
    void finish_step(Particles& p) { forces(p, true); }
    // A particle-only step (plus the gas force, if on).
    void step(Particles& p) {
        begin_step(p);
        finish_step(p);
    }
    // Include p.gas_fx, p.gas_fy in the total force (the coupled simulation; off by default).
    void add_gas_force(bool on) { add_gas_force_ = on; }
    // A part that acts on the pairs after the contact kernel (dem/pair_part.hpp; sintering's bonds,
    // parts/sintering_part.hpp): call before initialise(); the part must outlive the solver's steps. Without
    // one nothing of it runs and the pair loop is the one without it.
    void attach_pair_part(PairForcePart& part);
    bool has_pair_part() const { return pair_part_ != nullptr; }

    const DemStepStats& stats() const { return stats_; }
    std::int64_t rebuild_count() const { return rebuild_count_; }
    std::size_t pair_count() const { return partner_.size(); }
    std::size_t contact_count() const;  // pairs with nonzero spring history or overlap
    int threads() const { return threads_; }
    double dt() const { return dt_; }
    const ContactModel& model() const { return model_; }
    bool uniform_sizes() const { return uniform_; }
    const Box& box() const { return box_; }

    // The half list as it stands, for passes over the pairs outside the force kernels (contact heat,
    // dem/contact_heat.hpp): the pairs of particle i are [pair_row_starts()[i], pair_row_starts()[i+1]) with
    // partners pair_partners() (j > i); the pairs where j is the partner are partner_pairs()
    // [partner_pair_starts()[j], partner_pair_starts()[j+1]), in increasing pair index. last_order(): after
    // a rebuild, the new index k holds the particle that had index last_order()[k] before it.
    std::span<const std::int32_t> pair_row_starts() const { return row_start_; }
    std::span<const std::int32_t> pair_partners() const { return partner_; }
    std::span<const std::int32_t> partner_pair_starts() const { return col_start_; }
    std::span<const std::int32_t> partner_pairs() const { return col_pair_; }
    std::span<const std::int32_t> last_order() const { return order_; }
    // After particles_replaced (feed and withdrawal), for the rebuild it made: the index each particle had
    // before the change, indexed as last_order()'s values (-1: new); so the particle at new index k had index
    // replaced_from()[last_order()[k]] before it. Empty when the last rebuild was an ordinary one.
    std::span<const std::int32_t> replaced_from() const {
        return replaced_rebuild_ == rebuild_count_ ? std::span<const std::int32_t>(replaced_from_)
                                                   : std::span<const std::int32_t>();
    }
    // pair_rows()[m]: the row particle i of pair m; pair_origins()[m]: the index pair m had in the list
    // before the last rebuild, or -1 (new pair, or a list restored from a checkpoint): the pair field table's
    // carry follows it (a per-pair history is best a row of that table). near_walls()[i]: bit w set if
    // particle i may touch wall w (Wall, SlabWall) before the next rebuild.
    std::span<const std::int32_t> pair_rows() const { return pair_row_; }
    std::span<const std::int32_t> pair_origins() const { return pair_origin_; }
    std::span<const std::uint8_t> near_walls() const { return near_wall_; }

    // the tangential spring of every pair (2-D: along t; 3-D: its x component), m
    std::span<const double> springs() const { return *spring_; }
    std::span<const double> springs_y() const { return *spring_y_; }  // 3-D: its y and z components
    std::span<const double> springs_z() const { return *spring_z_; }
    // a normal law with a per-pair history (JKR): 1 where the pair has touched and still holds, else 0;
    // empty for the others
    std::span<const double> held() const { return row_values(held_); }

    // The per-pair histories (dem/pair_fields.hpp): a part that keeps one adds a row here when it is on (before
    // a checkpoint is restored); the DEM sizes it, carries it through every rebuild and compaction, and
    // checkpoints it.
    PairFields& pair_fields() { return pair_fields_; }
    const PairFields& pair_fields() const { return pair_fields_; }

    // Checkpoints: the pair list exactly as it is (rows, partners, every row of the pair field table, the
    // positions it was built at), so that the next rebuild comes at the same step and the forces sum in the
    // same order.
    // load_state needs initialise() to have been called for the same number of particles.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r, const Particles& p);

private:
    // the composition's kernel; with a pair part, the one that calls it in the steps where it acts (its
    // prepare) and the plain one in the others (a cold bed with sintering on: no bond, nothing above the
    // softening point), so that a part costs only its prepare where it has nothing to do
    void forces(Particles& p, bool kick) {
        if (pair_part_ && pair_part_->prepare(p, threads_)) {
            pair_step_ = pair_step();
            (this->*forces_part_)(p, kick);
        } else {
            (this->*forces_)(p, kick);
        }
    }
    template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
    void forces_of(Particles& p, bool kick);
    // forces_of's steps, inside its parallel region (dem_solver.cpp): the arrays and constants it reads
    // (force_arrays, before the region); pass 1, the thread's pairs (pair_pass); pass 2, the thread's
    // particles: 2-D finish_2d (the pair sums, gravity, side_walls_2d, the gas force, the kick), 3-D
    // finish_3d over [lo, hi) (gather_3d per particle: the pair sums, gravity and the side walls; then the
    // front and back walls, the gas force and the kick of each chunk). max_overlap: the thread's largest.
    struct ForceArrays;
    ForceArrays force_arrays(Particles& p);
    template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
    void pair_pass(Particles& p, const ForceArrays& a, int me, int team, double& max_overlap);
    template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
    void gather_3d(Particles& p, const ForceArrays& a, std::size_t i, double& max_overlap);
    template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
    void finish_3d(Particles& p, const ForceArrays& a, std::size_t lo, std::size_t hi, bool kick,
                   double& max_overlap);
    template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
    void side_walls_2d(Particles& p, const ForceArrays& a, std::size_t i, double ri, double& fxi, double& fyi,
                       double& tqi, double& max_overlap);
    template <class Normal, bool kUniform, bool kRolling, int kDim, bool kPart>
    void finish_2d(Particles& p, const ForceArrays& a, int me, int team, bool kick, double& max_overlap);
    using Kernel = void (DemSolver::*)(Particles&, bool);
    using KernelRows = std::array<std::array<std::array<Kernel, 2>, 2>, NormalLaws::size>;  // [law][uniform][rolling]
    template <bool kPart, int kDim, class... Laws>
    static constexpr KernelRows kernel_rows(NormalLawList<Laws...>);
    template <bool kUniform, int kDim>
    void begin_step_of(Particles& p);
    template <bool kUniform>
    int scan_candidates(const Particles& p, double cut2, const double* radius);
    void choose_kernel(const Particles& p);
    double held_reach(double r_max) const;  // m: how far apart a held contact of the largest pair holds
    void build_transpose();
    void transpose(std::int32_t span);
    void resize_pair_arrays();
    void balance_threads();
    // bit w: the particle may reach wall w (Wall, SlabWall) before the next rebuild
    int wall_flags(double x, double y, double z, double r) const;
    void mark_wall_candidates(const Particles& p);
    // the pair part's view of the list and this step's pair forces (pair_step, before the step's region)
    PairStep pair_step() const;
    // the list rebuild: sort by cell, count each particle's partners (true: some row overflowed its
    // candidate slots), fill the rows and carry the pair histories (returns the largest partner - row span)
    struct ListGeometry;
    void rebuild(Particles& p);
    void sort_by_cell(Particles& p);
    bool count_partners(const ListGeometry& g, std::size_t n);
    std::int32_t fill_list(Particles& p, const ListGeometry& g, bool overflow, bool carry);
    void fit_particle_count(std::size_t n);  // the per-particle scratch for n particles
    void bin(const Particles& p);
    void set_cells(double cutoff);

    ContactModel model_;
    Box box_;
    double dt_, gravity_, skin_, cutoff_ = 0;
    double grown_since_build_ = 0;  // m, the largest radius growth since the list was built (sizes_changed)
    // the kernel of the run's composition (choose_kernel), and the sizes when all particles are equal
    void (DemSolver::*forces_)(Particles&, bool) = nullptr;
    void (DemSolver::*forces_part_)(Particles&, bool) = nullptr;  // the same with the pair part's calls
    bool uniform_ = true;
    int dimension_ = 2;
    double uniform_radius_ = 0, uniform_mass_ = 0, uniform_inertia_ = 0;
    double rolling_stop_time_ = 0;  // s, rolling_stop_steps() x dt for the bed's sizes (rolling on)
    int threads_;
    bool history_ = false;  // the normal law keeps the per-pair "held" history (JKR)
    bool add_gas_force_ = false;
    DemStepStats stats_;
    std::int64_t rebuild_count_ = 0;

    // cell grid of the neighbour search; a 3-D slab at least kMinDepthCells cells deep is binned through its
    // depth too (ncz_ cells, z the fastest index), a thinner one in columns through the depth (ncz_ = 1)
    static constexpr int kMinDepthCells = 5;
    int ncx_ = 0, ncy_ = 0, ncz_ = 1;
    double cell_w_ = 0, cell_h_ = 0, cell_d_ = 0;
    // cell_of_: each particle's cell as bin() found it, in the order before the sort (order_)
    std::vector<std::int32_t> cell_start_, cell_cursor_, cell_of_, order_;
    // half list, CSR by particle
    std::vector<std::int32_t> row_start_, partner_, pair_row_;  // pair_row_[m]: the row particle i of pair m
    std::vector<std::int32_t> pair_origin_;  // pair_origins()
    // every per-pair history (pair_fields()); the DEM's own rows: the tangential spring of each pair (2-D:
    // along t; 3-D: the x component of the spring vector) and, in 3-D, its y and z components
    PairFields pair_fields_;
    std::vector<double>* spring_ = nullptr;
    std::vector<double>* spring_y_ = nullptr;
    std::vector<double>* spring_z_ = nullptr;
    std::vector<double> x_built_, y_built_, z_built_;
    // the transposed list: for each particle, the pairs in which it is the partner j, in increasing i
    // per-pair force on the row particle i and n x F_t (the torque on each particle is its radius times
    // that; in 2-D only the z component, F_t); with rolling resistance, the rolling torque on i (j receives
    // the opposite). The x and y torque components and fz exist in 3-D only.
    std::vector<double> pair_fx_, pair_fy_, pair_ft_, pair_roll_;
    std::vector<double> pair_fz_, pair_tx_, pair_ty_, pair_roll_x_, pair_roll_y_;
    std::vector<std::int32_t> col_start_, col_pair_;
    std::vector<std::int64_t> part_total_;  // scratch of build_transpose, one per thread part
    // per particle: bit w set if it may touch wall w before the next rebuild
    std::vector<std::uint8_t> near_wall_;
    // the particles of each thread in every pass: [thread_first_[t], thread_first_[t+1])
    std::vector<std::int32_t> thread_first_;
    // per thread: seconds in forces() and work done (particles + pairs) since the last split, and the
    // smoothed work per second; one cache line each (written every step by its own thread)
    struct alignas(64) ThreadSpeed {
        double busy = 0, work = 0, rate = 0;
    };
    std::vector<ThreadSpeed> speed_;
    std::vector<double> share_;
    // scratch (preallocated); candidates_: kCandidates partner slots per particle for the list build
    static constexpr std::int32_t kCandidates = 8;  // 2-D half list: 3 in a packed bed
    static constexpr int kMaxRanges = 10;  // bounds of a particle's candidate ranges: 4 in columns, 10 in z cells
    std::vector<std::int32_t> candidates_;
    Particles::Spares spares_;  // for Particles::permute
    std::vector<std::int32_t> row_count_;
    // particles_replaced: the index before the change of each particle (-1 new), read by the next rebuild
    std::vector<std::int32_t> replaced_from_;
    bool replaced_ = false;
    std::int64_t replaced_rebuild_ = -1;  // the rebuild count of particles_replaced's rebuild
    // the previous list during a rebuild (the pair histories are carried over from it)
    std::vector<std::int32_t> old_row_start_, old_partner_;
    // a law with history (JKR): per pair, 1 if it has touched and still holds (a row of the pair field
    // table, null for the other laws)
    std::vector<double>* held_ = nullptr;
    // the part acting on the pairs after the kernel (null: none) and its view of the arrays for this step
    PairForcePart* pair_part_ = nullptr;
    PairStep pair_step_{};
};

}  // namespace hotbed
