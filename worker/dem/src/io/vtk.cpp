// VTK XML PolyData writer: ASCII (readable by eye) or raw appended binary (exact, about half
// the size), both read by ParaView / VTK's vtkXMLPolyDataReader.
#include <cstdint>
#include <cstring>
#include <sstream>

#include "furrow/dem/io/particles.h"

namespace furrow::dem::io {
namespace {

// One DataArray: its XML attributes and its values as little-endian bytes (binary) or text.
class ArrayWriter {
 public:
  ArrayWriter(VtpEncoding enc, std::ostringstream& xml) : enc_(enc), xml_(xml) {}

  void doubles(const char* name, const std::vector<double>& v) {
    open("Float64", name, 1);
    if (enc_ == VtpEncoding::kAscii) {
      for (double x : v) xml_ << x << "\n";
    } else {
      put_block(v.data(), v.size() * sizeof(double));
    }
    close();
  }
  void vectors(const char* name, const std::vector<Vec3>& v) {
    open("Float64", name, 3);
    if (enc_ == VtpEncoding::kAscii) {
      for (const Vec3& x : v) xml_ << x.x << " " << x.y << " " << x.z << "\n";
    } else {
      std::vector<double> flat;
      flat.reserve(3 * v.size());
      for (const Vec3& x : v) flat.insert(flat.end(), {x.x, x.y, x.z});
      put_block(flat.data(), flat.size() * sizeof(double));
    }
    close();
  }
  void ints(const char* name, const std::vector<std::int64_t>& v) {
    open("Int64", name, 1);
    if (enc_ == VtpEncoding::kAscii) {
      for (std::size_t i = 0; i < v.size(); ++i) xml_ << v[i] << (i + 1 < v.size() ? " " : "\n");
    } else {
      put_block(v.data(), v.size() * sizeof(std::int64_t));
    }
    close();
  }
  const std::string& appended() const { return data_; }

 private:
  void open(const char* type, const char* name, int components) {
    xml_ << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\"";
    if (components > 1) xml_ << " NumberOfComponents=\"" << components << "\"";
    if (enc_ == VtpEncoding::kAscii) {
      xml_ << " format=\"ascii\">\n";
    } else {
      xml_ << " format=\"appended\" offset=\"" << data_.size() << "\"/>\n";
    }
  }
  void close() {
    if (enc_ == VtpEncoding::kAscii) xml_ << "        </DataArray>\n";
  }
  // Raw appended block: a UInt64 byte count, then the bytes (x86/ARM hosts are little-endian,
  // as the file header declares).
  void put_block(const void* p, std::size_t bytes) {
    const std::uint64_t n = bytes;
    data_.append(reinterpret_cast<const char*>(&n), sizeof n);
    data_.append(static_cast<const char*>(p), bytes);
  }

  VtpEncoding enc_;
  std::ostringstream& xml_;
  std::string data_;
};

}  // namespace

std::string format_vtp(const ParticleData& p, double time_s, VtpEncoding encoding) {
  p.validate();
  const std::size_t n = p.size();
  std::ostringstream s;
  s.precision(17);  // ASCII keeps doubles exact too
  s << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n"
       "  <PolyData>\n"
       "    <FieldData>\n"
       "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
       "format=\"ascii\">"
    << time_s
    << "</DataArray>\n"
       "    </FieldData>\n"
       "    <Piece NumberOfPoints=\""
    << n << "\" NumberOfVerts=\"" << n
    << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
       "      <PointData Scalars=\"radius\">\n";
  ArrayWriter w(encoding, s);
  w.doubles("radius", p.radius);
  if (!p.velocity.empty()) w.vectors("velocity", p.velocity);
  if (!p.spin.empty()) w.vectors("spin", p.spin);
  if (!p.displacement.empty()) w.vectors("displacement", p.displacement);
  if (!p.id.empty()) w.ints("id", p.id);
  if (!p.density.empty()) w.doubles("density", p.density);
  s << "      </PointData>\n      <Points>\n";
  w.vectors("position", p.position);
  s << "      </Points>\n      <Verts>\n";
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  w.ints("connectivity", connectivity);
  w.ints("offsets", offsets);
  s << "      </Verts>\n    </Piece>\n  </PolyData>\n";
  if (encoding == VtpEncoding::kBinary)
    s << "  <AppendedData encoding=\"raw\">\n   _" << w.appended() << "\n  </AppendedData>\n";
  s << "</VTKFile>\n";
  return s.str();
}

void write_vtp(const std::string& path, const ParticleData& p, double time_s,
               VtpEncoding encoding) {
  write_text_file(path, format_vtp(p, time_s, encoding));
}

void write_pvd(const std::string& path,
               const std::vector<std::pair<double, std::string>>& time_and_file) {
  std::ostringstream s;
  s.precision(17);
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, file] : time_and_file)
    s << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
  s << "  </Collection>\n</VTKFile>\n";
  write_text_file(path, s.str());
}

}  // namespace furrow::dem::io
