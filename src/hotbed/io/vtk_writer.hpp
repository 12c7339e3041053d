#pragma once
// ParaView outputs (VTK XML formats), as plain functions over plain arrays:
//   - particles as points:  PolyData (.vtp), one vertex cell per particle, every field as PointData;
//   - the gas grid:         RectilinearGrid (.vtr) with CELL fields (voidage, pressure, ...) and vectors;
//   - a time series:        a .pvd collection listing (time, file) so a run opens as one animation.
// Two encodings: kAscii (numbers printed shortest-round-trip, so they read back bit-exactly) and
// kAppendedRaw (little-endian binary after the XML, UInt64 block headers: about 5x faster and smaller).
// Every file goes through write_file_atomic (temporary + fsync + rename).
//
// ParaView: open particles.pvd, apply Glyph (Sphere), Scale Array = "diameter", Scale Factor = 1 for
// spheres at true size (the default sphere source has radius 0.5); "radius" is there too.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

enum class VtkEncoding { kAscii, kAppendedRaw };

// A named scalar field, one value per point (particle) or per cell.
struct NamedField {
    std::string name;
    std::span<const double> values;
};

// A named vector field (written as 3 components; z = 0 when its span is empty), e.g. velocity.
struct NamedVectorField {
    std::string name;
    std::span<const double> x, y, z = {};
};

// A named integer field (id as int32, tracer as uint8), written as Int32 / UInt8.
struct NamedIntField {
    std::string name;
    std::variant<std::span<const std::int32_t>, std::span<const std::uint8_t>> values;
};

// The particles of one snapshot. All spans must have size() == x.size().
struct VtpParticles {
    std::span<const double> x, y;  // m
    double z = 0.0;                // m, the same for all (0 or depth / 2), when z_values is empty
    std::span<const double> z_values;  // m, per particle (a 3-D slab)
    // Per-particle radius (m); when empty every particle gets `uniform_radius`. Written as "radius" and
    // "diameter" point fields.
    std::span<const double> radius;
    double uniform_radius = 0.0;
    std::vector<NamedField> scalars;
    std::vector<NamedVectorField> vectors;
    std::vector<NamedIntField> integers;
};

// The gas grid of one snapshot: cell fields have grid.cell_count() values, index grid.cell(i, j); with
// layers > 0 (the 3-D gas) grid.cell_count() x layers values, index grid.cell(i, j) + nx ny k, layer k from z
// = k dz to (k + 1) dz.
struct VtrGridFields {
    StaggeredGrid grid;
    double x0 = 0.0, y0 = 0.0;  // m, lower-left corner of the bed
    int layers = 0;             // 0: one sheet of cells at z = 0 (the x-y grid); > 0: cells through the depth
    double dz = 0.0;            // m, the layers' depth
    std::vector<NamedField> cell_scalars;
    std::vector<NamedVectorField> cell_vectors;
};

// The document text (no file I/O); throws hotbed::Error on mismatched sizes.
std::string particles_vtp_string(const VtpParticles& particles,
                                 VtkEncoding encoding = VtkEncoding::kAppendedRaw);
std::string grid_vtr_string(const VtrGridFields& fields, VtkEncoding encoding = VtkEncoding::kAppendedRaw);

void write_particles_vtp(const std::filesystem::path& path, const VtpParticles& particles,
                         VtkEncoding encoding = VtkEncoding::kAppendedRaw);
void write_grid_vtr(const std::filesystem::path& path, const VtrGridFields& fields,
                    VtkEncoding encoding = VtkEncoding::kAppendedRaw);

// Interstitial gas velocity at the cell centres (mean of the two faces, as cell_gas_velocity in
// gas/gas_state.hpp) from the staggered face arrays; out_x, out_y hold grid.cell_count() values.
void cell_centre_velocity(const StaggeredGrid& grid, std::span<const double> ux, std::span<const double> uy,
                          std::span<double> out_x, std::span<double> out_y);

// A ParaView collection (.pvd): one entry per snapshot; files are relative to the .pvd's folder.
class PvdCollection {
  public:
    void add(double time, const std::string& relative_file);
    // Rewrites the whole collection atomically (call after each add so a killed run stays readable).
    void write(const std::filesystem::path& path) const;
    std::string str() const;
    std::size_t size() const { return entries_.size(); }

  private:
    struct Entry {
        double time;
        std::string file;
    };
    std::vector<Entry> entries_;
};

}  // namespace hotbed
