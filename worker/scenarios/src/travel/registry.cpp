// The travelling run's measurements, in the order their values are written into the result
// (travel/measurement.h): a new measurement is one file and one line here.
#include "measurement.h"

namespace furrow::scenarios::travel {

std::vector<std::unique_ptr<TravelMeasurement>> travel_measurements(const TravelContext& c) {
  std::vector<std::unique_ptr<TravelMeasurement>> m;
  m.push_back(make_window_forces());
  if (c.spec.tool.kind == ToolKind::kDisc) m.push_back(make_disc_part_loads());
  m.push_back(make_engine_bookkeeping());
  m.push_back(make_throw_height_and_surcharge(c));
  m.push_back(make_running_section());
  m.push_back(make_disturbance());
  return m;
}

}  // namespace furrow::scenarios::travel
