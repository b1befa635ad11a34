// Measured-dataset commands: dataset add, list and show (docs/datasets.md).
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "cli_text.h"
#include "commands.h"
#include "furrow/spec/dataset.h"
#include "furrow/spec/validate.h"
#include "furrow/v1/dataset_service.grpc.pb.h"
#include "terminal_text.h"

namespace furrow::client::commands {

namespace v1 = furrow::v1;

namespace {

// A value as the dataset's CSV would hold it (the stream's default format).
std::string csv_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// One table row per measurement of row `index`.
void add_measurement_rows(const v1::DatasetRow& r, int index,
                          std::vector<std::vector<std::string>>* rows) {
  // A mean row's operating columns list its points, as the CSV does ("0;10;20").
  std::string gang, tilt, depth, speed;
  auto append = [](std::string& list, const char* sep, double v) {
    list += sep;
    list += csv_number(v);
  };
  for (const auto& p : furrow::spec::row_points(r)) {
    const char* sep = gang.empty() ? "" : ";";
    append(gang, sep, p.gang_angle_deg());
    append(tilt, sep, p.tilt_angle_deg());
    append(depth, sep, p.depth_m());
    append(speed, sep, p.speed_m_s());
  }
  const std::string id = r.row_id().empty() ? std::to_string(index) : r.row_id();
  for (const auto& m : r.measurements()) {
    rows->push_back({terminal_safe(id), terminal_safe(r.tool()),
                     r.soil().empty() ? "-" : terminal_safe(r.soil()), gang, tilt, depth, speed,
                     m.output(), csv_number(m.value()), m.sd() > 0 ? csv_number(m.sd()) : "-",
                     m.standard_error() > 0 ? csv_number(m.standard_error()) : "-",
                     m.count() > 0 ? std::to_string(m.count()) : "-", terminal_safe(m.note())});
  }
}

}  // namespace

int dataset_add(const Conn& c, const std::string& file, const std::string& name,
                const std::string& description, const std::string& soil_preset) {
  v1::AddDatasetRequest req;
  try {
    *req.mutable_dataset() = furrow::spec::read_dataset_file(file);
    furrow::spec::check_message_size(req.dataset(), "dataset");
  } catch (const furrow::loop::DatasetError& e) {
    throw Failure{e.what()};  // names the file, line and column
  } catch (const std::invalid_argument& e) {
    throw Failure{file + ": " + e.what()};
  }
  if (!name.empty()) req.mutable_dataset()->set_name(name);
  req.mutable_dataset()->set_description(description);
  if (!soil_preset.empty()) req.mutable_dataset()->mutable_soil()->set_preset(soil_preset);
  grpc::ClientContext ctx;
  c.setup(ctx);
  v1::AddDatasetResponse resp;
  check(v1::DatasetService::NewStub(c.channel)->AddDataset(&ctx, req, &resp), c);
  std::cout << resp.dataset_id() << "\n";
  return 0;
}

int dataset_list(const Conn& c) {
  grpc::ClientContext ctx;
  c.setup(ctx);
  v1::ListDatasetsResponse resp;
  check(
      v1::DatasetService::NewStub(c.channel)->ListDatasets(&ctx, v1::ListDatasetsRequest(), &resp),
      c);
  std::vector<std::vector<std::string>> rows;
  for (const auto& d : resp.datasets()) rows.push_back({d.dataset_id(), d.name(), d.description()});
  print_table({"dataset", "name", "description"}, rows);
  return 0;
}

int dataset_show(const Conn& c, const std::string& dataset_id) {
  grpc::ClientContext ctx;
  c.setup(ctx);
  v1::GetDatasetRequest req;
  req.set_dataset_id(dataset_id);
  v1::Dataset d;
  check(v1::DatasetService::NewStub(c.channel)->GetDataset(&ctx, req, &d), c);
  std::cout << d.dataset_id() << "  " << terminal_safe(d.name()) << "  soil "
            << (d.soil().preset().empty() ? "-" : terminal_safe(d.soil().preset())) << "  "
            << d.rows_size() << " rows\n";
  if (!d.description().empty()) std::cout << terminal_safe(d.description()) << "\n";
  for (const auto& line : d.comments()) std::cout << "# " << terminal_safe(line) << "\n";
  std::vector<std::vector<std::string>> rows;
  for (int i = 0; i < d.rows_size(); ++i) add_measurement_rows(d.rows(i), i, &rows);
  print_table({"row", "tool", "soil", "gang (deg)", "tilt (deg)", "depth (m)", "speed (m/s)",
               "output", "value (SI)", "sd", "se", "count", "note"},
              rows);
  return 0;
}

}  // namespace furrow::client::commands
