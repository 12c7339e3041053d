#pragma once
// A part that acts on the DEM's pairs after the contact kernel (issue 26): the DEM knows it only through
// this interface, so the part's law, state and scratch live with the part (sintering's bonds:
// parts/sintering_part.hpp) and the DEM includes none of it.
//
// The DEM calls it at fixed points of its own work:
//   - add_rows once, when the part is attached (before initialise): the part's per-pair histories become
//     rows of the DEM's pair field table (dem/pair_fields.hpp), which sizes, carries and checkpoints them;
//   - check_reach at initialise: the part refuses a neighbour skin that would drop pairs it acts on;
//   - list_rebuilt after every list rebuild (and a restored list): the part's per-pair scratch for the new
//     count, its per-pair caches dropped;
//   - histories_changed after the table was changed outside a step (a compaction after feed and withdrawal,
//     a checkpoint restored);
//   - prepare before each force pass, on one thread: whether the part acts this step (when not, the pass
//     runs as without the part);
//   - before_kernel and after_kernel inside the pass, for each thread's own contiguous range of pairs: the
//     part reads the kernel's outputs of those pairs and may replace them (the gather that follows sums what
//     stands). Each pair's result depends on that pair alone, so the results stay bit-identical for any
//     thread count.
// With a part attached, the DEM chooses the kernels that gather the pairs' moments (pair_roll) even without
// rolling resistance, since the part may write moments there.
#include <cstddef>
#include <cstdint>

#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/particles.hpp"

namespace hotbed {

class PairFields;

// The list and this step's per-pair forces as a part sees them in the pass (DemSolver's arrays; valid for the
// step). Per pair m of the half list: the row particle row_of[m] (i) and its partner partner[m] (j > i);
// the kernel's force on i (fx, fy, and in 3-D fz; j gets the opposite), its n x F_t (2-D: ft, the z
// component; 3-D: tx, ty, ft), the moment on i (roll, and in 3-D roll_x, roll_y: rolling resistance, or 0
// without it) and the tangential spring (spring; in 3-D spring_y, spring_z too). Without rolling resistance
// the kernel writes no moments: the DEM zeroes them at every rebuild, and a part that writes a pair's moment
// sets it back to 0 in the step it stops acting on that pair.
struct PairStep {
    const std::int32_t* row_of;
    const std::int32_t* partner;
    double *fx, *fy, *ft, *roll;
    double *fz, *tx, *ty, *roll_x, *roll_y;  // 3-D only (else null)
    double *spring, *spring_y, *spring_z;    // spring_y, spring_z: 3-D only
    // the run's contact model, step and dimension; with uniform sizes every particle's radius, mass and
    // inertia (the kernels' constants)
    const ContactModel* model;
    double dt;
    int dimension;
    bool uniform;
    double radius, mass, inertia;
};

class PairForcePart {
public:
    virtual ~PairForcePart() = default;
    virtual void add_rows(PairFields& rows) = 0;
    // throws hotbed::Error when a pair the part acts on can lie farther apart than the list keeps
    virtual void check_reach(double skin) const = 0;
    virtual void list_rebuilt(std::size_t pairs, int dimension) = 0;
    virtual void histories_changed() = 0;
    virtual bool prepare(const Particles& p, int threads) = 0;
    // the pairs [begin, end) of the thread share `share`, before and after the kernel computed them
    virtual void before_kernel(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end,
                               int share) = 0;
    virtual void after_kernel(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end,
                              int share) = 0;
};

}  // namespace hotbed
