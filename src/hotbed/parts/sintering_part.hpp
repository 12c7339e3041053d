#pragma once
// Sintering as one part (issue 26): the bonds of softened particles (the law: dem/sintering.hpp) acting on
// the DEM's pairs after the contact kernel, through the DEM's pair-part interface (dem/pair_part.hpp). It
// exists only when the case turns sintering on (Simulation makes it from the case's [sintering] keys,
// setup/parts_for_case.hpp, and attaches it to the DEM before the DEM's initialise), and owns:
//   - its per-pair histories, as rows of the DEM's pair field table (so sized, carried through every
//     rebuild and compaction, and checkpointed by the table): the neck s = x^2 ("sintering_neck"), the time
//     in touch above the softening point ("sintering_touch_time"), the bond's relative rotation
//     ("sintering_bond_rotation"; in a 3-D slab its x and y parts and its twist too);
//   - its cache of eta(T) per pair, two rows that are carried but not checkpointed (a restore takes them
//     again), and its scratch per pair (the springs before the kernel, the bonded pairs, the bond forces'
//     outputs);
//   - the bonds counted per thread share, which decide whether the next step's pass runs.
// Its state beyond the rows is derived: after a restore it is recounted from the necks (histories_changed)
// and the cache is rebuilt, so a restarted run is bit-identical with no checkpoint section of its own.
//
// The pass in each thread's own pairs: before the kernel (before_kernel), every pair's time in touch, the
// necks' growth (Frenkel) in contacts that have lasted longer than the run's longest collision, above the
// softening point, the list of bonded pairs and their springs; after it (after_kernel) each bond's law in place of the kernel's force, torque and moment (2-D: the vectorized
// bond_forces; 3-D: bond_law_3d per bonded pair). A bond breaks (s = 0) beyond its strengths or the bridge
// length, and the kernel's contact force then stands.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hotbed/dem/pair_part.hpp"
#include "hotbed/dem/sintering.hpp"

namespace hotbed {

class SinteringPart final : public PairForcePart {
public:
    explicit SinteringPart(const SinteringModel& model) : model_(model) {}
    SinteringPart(const SinteringPart&) = delete;  // its rows live in the DEM's table
    SinteringPart& operator=(const SinteringPart&) = delete;

    const SinteringModel& model() const { return model_; }
    // s = x^2 of every pair of the DEM's half list (0 = no bond), m^2; empty before it is attached
    std::span<const double> necks() const { return values(neck_); }
    std::size_t bond_count() const;  // pairs with a neck
    // the bond's relative rotation phi = integral of (omega_i - omega_j) dt of every pair (0 = no bond), rad.
    // In 3-D: the z component of its bending part; bond_rotations_x/_y the x and y components, bond_twists
    // its part along n (empty in 2-D)
    std::span<const double> bond_rotations() const { return values(roll_angle_); }
    std::span<const double> bond_rotations_x() const { return values(roll_angle_x_); }
    std::span<const double> bond_rotations_y() const { return values(roll_angle_y_); }
    std::span<const double> bond_twists() const { return values(twist_angle_); }

    // PairForcePart
    void add_rows(PairFields& rows) override;
    void check_reach(double skin) const override;
    void list_rebuilt(std::size_t pairs, int dimension) override;
    void histories_changed() override;
    bool prepare(const Particles& p, int threads) override;
    void before_kernel(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end,
                       int share) override;
    void after_kernel(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end,
                      int share) override;

private:
    static std::span<const double> values(const std::vector<double>* row) {
        return row ? std::span<const double>(*row) : std::span<const double>();
    }
    // the pass in 2-D and in a 3-D slab
    void bond_pass(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end, int share);
    void bond_pass_3d(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end, int share);
    // the growth of the growing pairs of [begin, end) whose eta(T) is not cached (stale[m] set)
    void grow_stale(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end, const double* stale);

    SinteringModel model_;
    // the rows of the DEM's pair field table (null until attached; the slab-only ones empty in 2-D)
    std::vector<double>* neck_ = nullptr;
    std::vector<double>* touch_time_ = nullptr;
    std::vector<double>* roll_angle_ = nullptr;
    std::vector<double>* roll_angle_x_ = nullptr;
    std::vector<double>* roll_angle_y_ = nullptr;
    std::vector<double>* twist_angle_ = nullptr;
    // scratch per pair of the list (a thread writes the slots of its own pairs): the bonded pairs' springs
    // before the kernel (packed in the list's order), the bonded pairs, and bond_forces' outputs for each
    std::vector<double> spring_before_, spring_before_y_, spring_before_z_;
    std::vector<std::int32_t> bonded_;
    std::vector<double> bond_fx_, bond_fy_, bond_ft_, bond_xi_, bond_phi_, bond_moment_, bond_holds_;
    // eta(T) of each growing pair at the mean temperature it was last taken at (eta_temperature_, 0: none):
    // the particles' temperatures change only in the steps that advance the energy balances
    // (time.energy_interval), so most steps reuse it, bit for bit, instead of an exp(). Cache rows of the pair
    // field table: carried through rebuilds (a settling bed rebuilds every few steps), not checkpointed
    std::vector<double>* eta_temperature_ = nullptr;
    std::vector<double>* eta_ = nullptr;
    bool touch_dirty_ = false;                // some time in touch may be nonzero
    std::vector<std::size_t> bonds_by_share_;  // bonds after the last pass, per thread share (summed: any bond)
    std::vector<std::size_t> listed_by_share_;  // this step's bonded pairs per thread share (before_kernel)
};

}  // namespace hotbed
