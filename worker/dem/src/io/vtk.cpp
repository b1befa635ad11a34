// VTK XML PolyData writer (ASCII): readable by ParaView and by eye.
#include <sstream>

#include "furrow/dem/io/particles.h"

namespace furrow::dem::io {
namespace {

void scalar_array(std::ostringstream& s, const char* type, const char* name, auto&& values) {
  s << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const auto& v : values) s << v << "\n";
  s << "        </DataArray>\n";
}

void vector_array(std::ostringstream& s, const char* name, const std::vector<Vec3>& values) {
  s << "        <DataArray type=\"Float64\" Name=\"" << name
    << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& v : values) s << v.x << " " << v.y << " " << v.z << "\n";
  s << "        </DataArray>\n";
}

}  // namespace

std::string format_vtp(const ParticleData& p, double time_s) {
  p.validate();
  const std::size_t n = p.size();
  std::ostringstream s;
  s.precision(12);
  s << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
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
  scalar_array(s, "Float64", "radius", p.radius);
  if (!p.velocity.empty()) vector_array(s, "velocity", p.velocity);
  if (!p.spin.empty()) vector_array(s, "spin", p.spin);
  if (!p.displacement.empty()) vector_array(s, "displacement", p.displacement);
  if (!p.id.empty()) scalar_array(s, "Int64", "id", p.id);
  if (!p.density.empty()) scalar_array(s, "Float64", "density", p.density);
  s << "      </PointData>\n      <Points>\n";
  vector_array(s, "position", p.position);
  s << "      </Points>\n      <Verts>\n"
       "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) s << i << (i + 1 < n ? " " : "\n");
  s << "        </DataArray>\n"
       "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) s << i + 1 << (i + 1 < n ? " " : "\n");
  s << "        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return s.str();
}

void write_vtp(const std::string& path, const ParticleData& p, double time_s) {
  write_text_file(path, format_vtp(p, time_s));
}

void write_pvd(const std::string& path,
               const std::vector<std::pair<double, std::string>>& time_and_file) {
  std::ostringstream s;
  s.precision(12);
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, file] : time_and_file)
    s << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
  s << "  </Collection>\n</VTKFile>\n";
  write_text_file(path, s.str());
}

}  // namespace furrow::dem::io
