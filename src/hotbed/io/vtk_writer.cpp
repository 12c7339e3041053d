#include "hotbed/io/vtk_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <iterator>
#include <type_traits>

#include "hotbed/core/error.hpp"
#include "hotbed/io/output_files.hpp"

namespace hotbed {

namespace {

template <class T>
constexpr const char* vtk_type_name() {
    if constexpr (std::is_same_v<T, double>)
        return "Float64";
    else if constexpr (std::is_same_v<T, std::int32_t>)
        return "Int32";
    else
        return "UInt8";
}

// Builds one VTK XML document: DataArray elements go inline (ascii) or into the appended block (raw).
class VtkDocument {
  public:
    VtkDocument(VtkEncoding encoding, const char* type) : encoding_(encoding) {
        xml("<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"LittleEndian\" "
            "header_type=\"UInt64\">\n",
            type);
    }

    template <class... Args>
    void xml(fmt::format_string<Args...> f, Args&&... args) {
        fmt::format_to(std::back_inserter(xml_), f, std::forward<Args>(args)...);
    }

    // One DataArray of n tuples of `components` values of type T; value(i, c) gives component c of tuple i.
    template <class T, class ValueOf>
    void data_array(std::string_view name, int components, std::size_t n, ValueOf value) {
        xml("        <DataArray type=\"{}\"", vtk_type_name<T>());
        if (!name.empty()) xml(" Name=\"{}\"", markup_escape(name));
        if (components != 1) xml(" NumberOfComponents=\"{}\"", components);
        if (encoding_ == VtkEncoding::kAscii) {
            xml(" format=\"ascii\">\n");
            // Shortest round-trip text: reads back bit-exactly. Scalars 8 to a line, one tuple a line.
            for (std::size_t i = 0; i < n; ++i) {
                for (int c = 0; c < components; ++c) {
                    const T v = value(i, c);
                    if constexpr (std::is_same_v<T, std::uint8_t>)
                        fmt::format_to(out(), "{}", unsigned(v));
                    else
                        fmt::format_to(out(), "{}", v);
                    const bool line_end =
                        c + 1 == components && (components > 1 || (i + 1) % 8 == 0 || i + 1 == n);
                    xml_.push_back(line_end ? '\n' : ' ');
                }
            }
            xml("        </DataArray>\n");
        } else {
            xml(" format=\"appended\" offset=\"{}\"/>\n", appended_.size());
            const std::uint64_t bytes = std::uint64_t(n) * components * sizeof(T);
            const std::size_t start = appended_.size();
            appended_.resize(start + sizeof(bytes) + bytes);
            char* p = appended_.data() + start;
            std::memcpy(p, &bytes, sizeof(bytes));  // little-endian hosts only (x86-64, aarch64)
            p += sizeof(bytes);
            for (std::size_t i = 0; i < n; ++i)
                for (int c = 0; c < components; ++c) {
                    const T v = value(i, c);
                    std::memcpy(p, &v, sizeof(T));
                    p += sizeof(T);
                }
        }
    }

    void scalar(const NamedField& f) {
        data_array<double>(f.name, 1, f.values.size(), [&](std::size_t i, int) { return f.values[i]; });
    }
    void vector(const NamedVectorField& f) {
        data_array<double>(f.name, 3, f.x.size(), [&](std::size_t i, int c) {
            return c == 0 ? f.x[i] : c == 1 ? f.y[i] : f.z.empty() ? 0.0 : f.z[i];
        });
    }
    void integer(const NamedIntField& f) {
        std::visit(
            [&](auto values) {
                using T = typename decltype(values)::value_type;
                data_array<std::remove_cv_t<T>>(f.name, 1, values.size(),
                                                [&](std::size_t i, int) { return values[i]; });
            },
            f.values);
    }

    std::string finish() {
        if (encoding_ == VtkEncoding::kAppendedRaw) {
            xml("  <AppendedData encoding=\"raw\">\n   _");
            xml_.append(appended_.data(), appended_.data() + appended_.size());
            xml("\n  </AppendedData>\n");
        }
        xml("</VTKFile>\n");
        return std::string(xml_.data(), xml_.size());
    }

  private:
    auto out() { return std::back_inserter(xml_); }

    VtkEncoding encoding_;
    fmt::memory_buffer xml_;
    std::string appended_;
};

std::size_t int_field_size(const NamedIntField& f) {
    return std::visit([](auto values) { return values.size(); }, f.values);
}

void check_size(std::string_view what, std::string_view name, std::size_t got, std::size_t want) {
    if (got != want)
        throw Error(
            fmt::format("VTK output: {} field '{}' has {} values, expected {}", what, name, got, want));
}

}  // namespace

std::string particles_vtp_string(const VtpParticles& p, VtkEncoding encoding) {
    const std::size_t n = p.x.size();
    check_size("particle", "y", p.y.size(), n);
    if (!p.radius.empty()) check_size("particle", "radius", p.radius.size(), n);
    for (const auto& f : p.scalars) check_size("particle", f.name, f.values.size(), n);
    if (!p.z_values.empty()) check_size("particle", "z", p.z_values.size(), n);
    for (const auto& f : p.vectors) {
        check_size("particle", f.name, f.x.size(), n);
        check_size("particle", f.name, f.y.size(), n);
        if (!f.z.empty()) check_size("particle", f.name, f.z.size(), n);
    }
    for (const auto& f : p.integers) check_size("particle", f.name, int_field_size(f), n);

    VtkDocument doc(encoding, "PolyData");
    doc.xml(
        "  <PolyData>\n    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
        "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <PointData",
        n);
    if (!p.scalars.empty()) doc.xml(" Scalars=\"{}\"", markup_escape(p.scalars.front().name));
    if (!p.vectors.empty()) doc.xml(" Vectors=\"{}\"", markup_escape(p.vectors.front().name));
    doc.xml(">\n");
    const auto radius = [&](std::size_t i) { return p.radius.empty() ? p.uniform_radius : p.radius[i]; };
    doc.data_array<double>("radius", 1, n, [&](std::size_t i, int) { return radius(i); });
    doc.data_array<double>("diameter", 1, n, [&](std::size_t i, int) { return 2.0 * radius(i); });
    for (const auto& f : p.scalars) doc.scalar(f);
    for (const auto& f : p.vectors) doc.vector(f);
    for (const auto& f : p.integers) doc.integer(f);
    doc.xml("      </PointData>\n      <Points>\n");
    doc.data_array<double>("", 3, n, [&](std::size_t i, int c) {
        return c == 0 ? p.x[i] : c == 1 ? p.y[i] : p.z_values.empty() ? p.z : p.z_values[i];
    });
    doc.xml("      </Points>\n      <Verts>\n");
    doc.data_array<std::int32_t>("connectivity", 1, n, [](std::size_t i, int) { return std::int32_t(i); });
    doc.data_array<std::int32_t>("offsets", 1, n, [](std::size_t i, int) { return std::int32_t(i + 1); });
    doc.xml("      </Verts>\n    </Piece>\n  </PolyData>\n");
    return doc.finish();
}

std::string grid_vtr_string(const VtrGridFields& g, VtkEncoding encoding) {
    const StaggeredGrid& grid = g.grid;
    const int nz = g.layers;
    const std::size_t n = grid.cell_count() * std::size_t(std::max(nz, 1));
    for (const auto& f : g.cell_scalars) check_size("cell", f.name, f.values.size(), n);
    for (const auto& f : g.cell_vectors) {
        check_size("cell", f.name, f.x.size(), n);
        check_size("cell", f.name, f.y.size(), n);
    }

    VtkDocument doc(encoding, "RectilinearGrid");
    doc.xml(
        "  <RectilinearGrid WholeExtent=\"0 {0} 0 {1} 0 {2}\">\n    <Piece Extent=\"0 {0} 0 {1} 0 {2}\">\n"
        "      <CellData",
        grid.nx, grid.ny, nz);
    if (!g.cell_scalars.empty()) doc.xml(" Scalars=\"{}\"", markup_escape(g.cell_scalars.front().name));
    if (!g.cell_vectors.empty()) doc.xml(" Vectors=\"{}\"", markup_escape(g.cell_vectors.front().name));
    doc.xml(">\n");
    for (const auto& f : g.cell_scalars) doc.scalar(f);
    for (const auto& f : g.cell_vectors) doc.vector(f);
    doc.xml("      </CellData>\n      <Coordinates>\n");
    doc.data_array<double>("x", 1, std::size_t(grid.nx) + 1,
                           [&](std::size_t i, int) { return g.x0 + double(i) * grid.dx; });
    doc.data_array<double>("y", 1, std::size_t(grid.ny) + 1,
                           [&](std::size_t j, int) { return g.y0 + double(j) * grid.dy; });
    doc.data_array<double>("z", 1, std::size_t(nz) + 1, [&](std::size_t k, int) { return double(k) * g.dz; });
    doc.xml("      </Coordinates>\n    </Piece>\n  </RectilinearGrid>\n");
    return doc.finish();
}

void write_particles_vtp(const std::filesystem::path& path, const VtpParticles& particles,
                         VtkEncoding encoding) {
    write_file_atomic(path, particles_vtp_string(particles, encoding));
}

void write_grid_vtr(const std::filesystem::path& path, const VtrGridFields& fields, VtkEncoding encoding) {
    write_file_atomic(path, grid_vtr_string(fields, encoding));
}

void cell_centre_velocity(const StaggeredGrid& grid, std::span<const double> ux, std::span<const double> uy,
                          std::span<double> out_x, std::span<double> out_y) {
    check_size("face", "ux", ux.size(), grid.face_x_count());
    check_size("face", "uy", uy.size(), grid.face_y_count());
    check_size("cell", "out_x", out_x.size(), grid.cell_count());
    check_size("cell", "out_y", out_y.size(), grid.cell_count());
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            out_x[grid.cell(i, j)] = 0.5 * (ux[grid.face_x(i, j)] + ux[grid.face_x(i + 1, j)]);
            out_y[grid.cell(i, j)] = 0.5 * (uy[grid.face_y(i, j)] + uy[grid.face_y(i, j + 1)]);
        }
}

void PvdCollection::add(double time, const std::string& relative_file) {
    entries_.push_back({time, relative_file});
}

std::string PvdCollection::str() const {
    std::string s =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n  <Collection>\n";
    for (const auto& e : entries_)
        s += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", e.time,
                         markup_escape(e.file));
    return s + "  </Collection>\n</VTKFile>\n";
}

void PvdCollection::write(const std::filesystem::path& path) const {
    write_file_atomic(path, str());
}

}  // namespace hotbed
