#include "io/vtu.hpp"

#include <cstdint>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "io/atomic_file.hpp"

namespace pfsph::io {

namespace {

std::string xml_comment(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '-' && i + 1 < s.size() && s[i + 1] == '-') {
      out += "- ";
      continue;
    }  // "--" is not allowed in comments
    out += s[i];
  }
  return out;
}

struct Array {
  std::string name, type;
  int components;
  std::vector<char> bytes;
};

template <class T>
void append(std::vector<char>& b, T v) {
  const auto* c = reinterpret_cast<const char*>(&v);
  b.insert(b.end(), c, c + sizeof(T));
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const ParticleSet& p, const std::vector<std::size_t>& slots,
               const std::string& comment) {
  const std::size_t n = slots.size();
  Array points{"Points", "Float64", 3, {}}, id{"id", "UInt32", 1, {}}, kind{"kind", "UInt8", 1, {}},
      vel{"velocity", "Float64", 3, {}}, acc{"acceleration", "Float64", 3, {}}, rho{"density", "Float64", 1, {}},
      pre{"pressure", "Float64", 1, {}}, conn{"connectivity", "Int64", 1, {}}, offs{"offsets", "Int64", 1, {}},
      types{"types", "UInt8", 1, {}};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = slots[k];
    for (int d = 0; d < 3; ++d) append(points.bytes, p.x[i][d]);
    for (int d = 0; d < 3; ++d) append(vel.bytes, p.v[i][d]);
    for (int d = 0; d < 3; ++d) append(acc.bytes, p.a[i][d]);
    append(id.bytes, p.id[i]);
    append(kind.bytes, static_cast<std::uint8_t>(p.kind[i]));
    append(rho.bytes, p.rho[i]);
    append(pre.bytes, p.P[i]);
    append(conn.bytes, static_cast<std::int64_t>(k));
    append(offs.bytes, static_cast<std::int64_t>(k + 1));
    append(types.bytes, static_cast<std::uint8_t>(1));  // VTK_VERTEX
  }
  std::vector<Array*> point_data = {&id, &kind, &vel, &acc, &rho, &pre};
  std::vector<Array*> cells = {&conn, &offs, &types};
  std::uint64_t offset = 0;
  std::ostringstream head;
  auto decl = [&](const Array& a) {
    head << "        <DataArray type=\"" << a.type << "\" Name=\"" << a.name << "\" NumberOfComponents=\""
         << a.components << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
    offset += sizeof(std::uint64_t) + a.bytes.size();
  };
  head << "<?xml version=\"1.0\"?>\n<!-- " << xml_comment(comment) << " -->\n"
       << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
       << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
       << "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n";
  for (auto* a : point_data) decl(*a);
  head << "      </PointData>\n      <Points>\n";
  decl(points);
  head << "      </Points>\n      <Cells>\n";
  for (auto* a : cells) decl(*a);
  head << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  write_atomically(path, [&](std::ostream& out) {
    out << head.str();
    auto blob = [&](const Array& a) {
      const std::uint64_t len = a.bytes.size();
      out.write(reinterpret_cast<const char*>(&len), sizeof len);
      out.write(a.bytes.data(), static_cast<std::streamsize>(a.bytes.size()));
    };
    for (auto* a : point_data) blob(*a);
    blob(points);
    for (auto* a : cells) blob(*a);
    out << "\n  </AppendedData>\n</VTKFile>\n";
  });
}

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  write_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  "
           "<Collection>\n"
        << std::setprecision(17);
    for (const auto& e : entries)
      out << "    <DataSet timestep=\"" << e.time << "\" group=\"\" part=\"" << e.part << "\" file=\"" << e.file
          << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace pfsph::io
