// Final-state snapshot as VTK XML PolyData: the engine's writer (worker/dem/src/io/vtk.cpp) for
// positions, radii, ids and displacements, plus the disturbed flag as a UInt8 point array. ASCII
// so the extra array can be spliced into PointData without appended-data offsets.
#include <sstream>
#include <stdexcept>

#include "furrow/dem/io/particles.h"
#include "furrow/scenarios/pictures.h"

namespace furrow::scenarios {

std::string snapshot_vtp(const Snapshot& before, const Snapshot& after,
                         const std::vector<bool>& moved, double time_s) {
  const std::size_t n = after.positions.size();
  if (before.positions.size() != n || moved.size() != n || after.radii.size() != n)
    throw std::invalid_argument("snapshot_vtp: before, after and moved must have the same length");
  dem::io::ParticleData p;
  p.position = after.positions;
  p.radius = after.radii;
  p.id.resize(n);
  p.displacement.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = static_cast<std::int64_t>(i);
    p.displacement[i] = after.positions[i] - before.positions[i];
  }
  std::string xml = dem::io::format_vtp(p, time_s, dem::io::VtpEncoding::kAscii);
  std::ostringstream flag;
  flag << "        <DataArray type=\"UInt8\" Name=\"disturbed\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) flag << (moved[i] ? '1' : '0') << (i + 1 < n ? ' ' : '\n');
  flag << "        </DataArray>\n";
  const std::string close = "      </PointData>\n";
  const auto at = xml.find(close);
  if (at == std::string::npos) throw std::logic_error("snapshot_vtp: no PointData in the VTK text");
  xml.insert(at, flag.str());
  return xml;
}

}  // namespace furrow::scenarios
