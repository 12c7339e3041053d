#pragma once
// What a run writes besides its summary: the columns of the time series (one table: name, unit, meaning,
// when present, value), the analysis observers sampled at each output row (degree of mixing, hot spots,
// and from output.average_start the voidage histogram, the vertical temperature profiles and the solid
// velocity field), snapshots at each output.snapshot_interval (VTK for ParaView, PNG pictures), and the
// files written at the end.
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hotbed/analysis/agglomerates.hpp"
#include "hotbed/analysis/bubbles.hpp"
#include "hotbed/analysis/defluidization.hpp"
#include "hotbed/analysis/hot_spot_measures.hpp"
#include "hotbed/analysis/hot_spots.hpp"
#include "hotbed/analysis/mixing_index.hpp"
#include "hotbed/analysis/profiles.hpp"
#include "hotbed/analysis/size_classes.hpp"
#include "hotbed/analysis/voidage_histogram.hpp"
#include "hotbed/io/output_files.hpp"
#include "hotbed/io/vtk_writer.hpp"
#include "hotbed/simulation.hpp"

namespace hotbed {

// What the observers of RunOutputs found at a time-series row (RunOutputs::sample_row), for the columns.
struct RowAnalysis {
    double mixing = 0, mixing_r = 0;  // sigma/sigma_0 and sigma/sigma_r (Eqs. 9-12), NaN before mixing starts
    HotSpotState hot;
    BubbleStatistics bubbles;
    PhaseGasTemperatures phase_gas{};
    double p999_temperature = 0;
    HottestCell hottest_cell;
    HottestParticle hottest_interior;
    AgglomerateStatistics agglomerates;
    double pressure_drop_over_weight = 0;  // NaN without gas
    double defluidized = 0;                // 1 while flagged, else 0
};

// The sources of a row: the simulation now, its observations and the observers' analysis of them.
struct RowValues {
    const Simulation& sim;
    const BedObservations& bed;
    const RowAnalysis& analysis;
};

// When a column is in timeseries.csv: always (NaN or 0 where its model is off, so the paper's files keep
// their columns), with growth on (the population), or with growth and a feed.
enum class ColumnWhen { kAlways, kGrowth, kFeed, kDepth };
bool column_present(ColumnWhen when, const Simulation& sim);
std::string_view column_when_text(ColumnWhen when);

// One column of timeseries.csv: the table of them (time_series_columns(), in the file's order) is the only
// list; the header, every row and the check of the README's list walk it.
struct TimeSeriesColumn {
    std::string_view name;
    std::string_view unit;     // SI; "-" for ratios and counts
    std::string_view meaning;  // one line
    ColumnWhen when;
    double (*value)(const RowValues&);
};
std::span<const TimeSeriesColumn> time_series_columns();
// The header and one row of the run's time series (the columns present for this simulation).
std::vector<std::string> time_series_header(const Simulation& sim);
void time_series_row(const RowValues& v, std::vector<double>& row);

class RunOutputs {
public:
    // The lowest band of the bed whose bubble and emulsion gas temperatures get columns of their own (m): the
    // gas warms within the lowest few centimetres (Fig. 7), where the two phases differ most.
    static constexpr double kLowBandHeight = 0.03;
    RunOutputs(const Simulation& sim, std::filesystem::path dir);

    // The observers at a time-series row (call once per row), with the row's Simulation::observe(): what
    // they found, for the columns of time_series_columns(); valid until the next call.
    const RowAnalysis& sample_row(const Simulation& sim, const BedObservations& bed);
    // A snapshot: VTK files and pictures (as the case asks).
    void snapshot(const Simulation& sim);
    // The averaged fields (CSV), the end pictures and the .pvd collections.
    void finish(const Simulation& sim, const std::filesystem::path& timeseries_csv);
    // size_distribution.csv (only where sizes vary: growth, or a polydisperse bed; analysis/size_classes.hpp):
    // on a restart its rows up to t are taken over (from the file, when there is one); flush() writes it now.
    void resume_size_distribution(double t);
    void flush();
    bool sizes_vary() const { return sizes_vary_; }

    // Checkpoints: everything accumulated so far (tracers by id, hot-spot times, averages, the .pvd lists,
    // the snapshot index). load_state needs a RunOutputs built for the same case.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

    const HotSpotState& hot_spots() const { return hot_.state(); }
    // Sintering's agglomerates at the last row, and the defluidization watch (every run with gas).
    const AgglomerateStatistics& agglomerates() const { return agglomerates_.last(); }
    const DefluidizationState& defluidization() const { return defluidization_.state(); }
    // The robust hot-spot measures of the last row (analysis/hot_spot_measures.hpp).
    double last_p999_temperature() const { return last_p999_; }
    HottestCell hottest_cell() const { return cell_temperature_.hottest(); }
    const HottestParticle& last_hottest_interior() const { return last_interior_; }
    double last_mixing() const { return last_m_; }
    double last_row_time() const { return last_row_time_; }
    int snapshots() const { return snapshot_index_; }
    std::vector<std::string> pictures() const { return pictures_; }

private:
    void write_agglomerates(const Simulation& sim, int k);
    void sample_sizes(const Simulation& sim);
    void size_pictures(const Simulation& sim);
    void resolved_grid_fields(const Simulation& sim, VtrGridFields& vg);  // the 3-D gas's grid.vtr
    void resolved_pictures(const Simulation& sim, int k, const std::string& title);  // its slices

    std::filesystem::path dir_;
    Case case_;
    MixingIndex mixing_;
    TracerTags tracers_;
    HotSpotTracker hot_;
    BubbleFinder bubbles_;
    CellTemperatureAverage cell_temperature_;
    std::vector<double> quantile_scratch_;  // reserved for the bed: nth_element without allocation
    double last_p999_ = std::numeric_limits<double>::quiet_NaN();
    HottestParticle last_interior_;
    double last_row_time_ = 0;
    bool first_row_ = true;
    RowAnalysis row_;
    VoidageHistogram histogram_;
    VerticalProfiles profiles_;
    SolidVelocityField solid_velocity_;
    PvdCollection pvd_particles_, pvd_grid_;
    std::vector<std::pair<double, std::string>> pvd_particle_entries_, pvd_grid_entries_;  // the same lists
    int snapshot_index_ = 0;
    double last_m_ = 0;
    AgglomerateTracker agglomerates_;
    double agglomerates_time_ = -1;  // the time of its last update
    DefluidizationWatch defluidization_;
    std::vector<double> agglomerate_rank_;  // pictures: per particle its agglomerate's rank, NaN for none
    std::vector<std::string> pictures_;
    std::vector<double> cell_vx_, cell_vy_, cell_vz_, slice_;
    // Particles by diameter class: fixed edges (m; checkpointed), the classes of the last row, the file.
    bool sizes_vary_ = false;
    std::vector<double> size_edges_;
    std::vector<SizeClass> size_classes_;
    std::optional<TimeSeriesFile> size_file_;
    std::vector<double> size_row_, diameter_mm_;
};

}  // namespace hotbed
