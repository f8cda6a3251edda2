// write_tables: every table streamed to its file in the devkit's layout and field order.
#include <exception>
#include <filesystem>

#include <tbb/task_group.h>

#include "datasets/nuscenes/json_writer.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/tables_parse.hpp"
#include "src/core/error.hpp"
#include "src/core/interrupt_cleanup.hpp"

namespace sot::nuscenes {
namespace {

using json::TableWriter;

void write(TableWriter& w, const Log& r) {
  w.key("token"), w.token(r.token);
  w.key("logfile"), w.string(r.logfile);
  w.key("vehicle"), w.string(r.vehicle);
  w.key("date_captured"), w.string(r.date_captured);
  w.key("location"), w.string(r.location);
}

void write(TableWriter& w, const Scene& r) {
  w.key("token"), w.token(r.token);
  w.key("log_token"), w.token(r.log_token);
  w.key("nbr_samples"), w.integer(r.nbr_samples);
  w.key("first_sample_token"), w.token(r.first_sample_token);
  w.key("last_sample_token"), w.token(r.last_sample_token);
  w.key("name"), w.string(r.name);
  w.key("description"), w.string(r.description);
}

void write(TableWriter& w, const Sample& r) {
  w.key("token"), w.token(r.token);
  w.key("timestamp"), w.integer(r.timestamp);
  w.key("prev"), w.token(r.prev);
  w.key("next"), w.token(r.next);
  w.key("scene_token"), w.token(r.scene_token);
}

void write(TableWriter& w, const Sensor& r) {
  w.key("token"), w.token(r.token);
  w.key("channel"), w.string(r.channel);
  w.key("modality"), w.string(r.modality);
}

void write(TableWriter& w, const CalibratedSensor& r) {
  w.key("token"), w.token(r.token);
  w.key("sensor_token"), w.token(r.sensor_token);
  w.key("translation"), w.numbers(r.translation, "translation");
  w.key("rotation"), w.numbers(r.rotation, "rotation");
  w.key("camera_intrinsic");
  if (!r.camera_intrinsic) {
    w.raw("[]");
    return;
  }
  w.raw("[\n");
  for (int row = 0; row < 3; ++row) {
    if (row > 0) w.raw(",\n");
    const std::array<double, 3> values = {(*r.camera_intrinsic)(row, 0), (*r.camera_intrinsic)(row, 1),
                                          (*r.camera_intrinsic)(row, 2)};
    w.numbers(values, "camera_intrinsic");
  }
  w.raw("\n]");
}

void write(TableWriter& w, const EgoPose& r) {
  w.key("token"), w.token(r.token);
  w.key("timestamp"), w.integer(r.timestamp);
  w.key("rotation"), w.numbers(r.rotation, "rotation");
  w.key("translation"), w.numbers(r.translation, "translation");
}

void write(TableWriter& w, const SampleData& r) {
  w.key("token"), w.token(r.token);
  w.key("sample_token"), w.token(r.sample_token);
  w.key("ego_pose_token"), w.token(r.ego_pose_token);
  w.key("calibrated_sensor_token"), w.token(r.calibrated_sensor_token);
  w.key("timestamp"), w.integer(r.timestamp);
  w.key("fileformat"), w.string(r.fileformat);
  w.key("is_key_frame"), w.boolean(r.is_key_frame);
  w.key("height"), w.integer(r.height);
  w.key("width"), w.integer(r.width);
  w.key("filename"), w.string(r.filename);
  w.key("prev"), w.token(r.prev);
  w.key("next"), w.token(r.next);
}

void write(TableWriter& w, const Category& r) {
  w.key("token"), w.token(r.token);
  w.key("name"), w.string(r.name);
  w.key("description"), w.string(r.description);
  if (r.index) w.key("index"), w.integer(*r.index);
}

void write(TableWriter& w, const Attribute& r) {
  w.key("token"), w.token(r.token);
  w.key("name"), w.string(r.name);
  w.key("description"), w.string(r.description);
}

void write(TableWriter& w, const Visibility& r) {
  w.key("description"), w.string(r.description);
  w.key("token"), w.string(r.token);
  w.key("level"), w.string(r.level);
}

void write(TableWriter& w, const Instance& r) {
  w.key("token"), w.token(r.token);
  w.key("category_token"), w.token(r.category_token);
  w.key("nbr_annotations"), w.integer(r.nbr_annotations);
  w.key("first_annotation_token"), w.token(r.first_annotation_token);
  w.key("last_annotation_token"), w.token(r.last_annotation_token);
}

void write(TableWriter& w, const SampleAnnotation& r) {
  w.key("token"), w.token(r.token);
  w.key("sample_token"), w.token(r.sample_token);
  w.key("instance_token"), w.token(r.instance_token);
  w.key("visibility_token"), w.string(r.visibility_token);
  w.key("attribute_tokens");
  if (r.attribute_tokens.empty()) {
    w.raw("[]");
  } else {
    w.raw("[\n");
    for (std::size_t k = 0; k < r.attribute_tokens.size(); ++k) {
      if (k > 0) w.raw(",\n");
      w.token(r.attribute_tokens[k]);
    }
    w.raw("\n]");
  }
  w.key("translation"), w.numbers(r.translation, "translation");
  w.key("size"), w.numbers(r.size, "size");
  w.key("rotation"), w.numbers(r.rotation, "rotation");
  w.key("prev"), w.token(r.prev);
  w.key("next"), w.token(r.next);
  w.key("num_lidar_pts"), w.integer(r.num_lidar_pts);
  w.key("num_radar_pts"), w.integer(r.num_radar_pts);
}

template <class Record>
void write_table(const std::vector<Record>& records, const std::filesystem::path& dir) {
  const std::string file = (dir / (std::string(detail::table_name<Record>()) + ".json")).string();
  TableWriter w(file);
  w.begin_table(records.empty());
  for (std::size_t i = 0; i < records.size(); ++i) {
    w.begin_record(i == 0);
    try {
      write(w, records[i]);
    } catch (const json::UnwritableValue& e) {
      throw InputError(file, "token " + detail::token_text(records[i]) + ": field \"" + e.field + "\"",
                       "not a finite number, which JSON cannot hold");
    }
    w.end_record();
  }
  w.end_table(records.empty());
  w.commit();
}

}  // namespace

void write_tables(const Tables& t, const std::string& dataroot, const std::string& version) {
  const std::filesystem::path dir = std::filesystem::path(dataroot) / version;
  std::error_code ec;
  {
    // As a write (interrupt_cleanup.hpp): an interrupt's cleanup never races a folder back into
    // a staging folder it has just removed.
    const WriteInProgress writing;
    std::filesystem::create_directories(dir, ec);
  }
  if (ec) throw InputError(dir.string(), "", "cannot create the table folder: " + ec.message());
  constexpr int kTables = 12;
  std::exception_ptr errors[kTables];
  tbb::task_group group;
  const auto run = [&](int slot, const auto& table) {
    group.run([&, slot] {
      try {
        write_table(table, dir);
      } catch (...) {
        errors[slot] = std::current_exception();
      }
    });
  };
  run(6, t.sample_data);  // largest first; errors reported in the order of the Tables struct
  run(5, t.ego_pose);
  run(11, t.sample_annotation);
  run(0, t.log);
  run(1, t.scene);
  run(2, t.sample);
  run(3, t.sensor);
  run(4, t.calibrated_sensor);
  run(7, t.category);
  run(8, t.attribute);
  run(9, t.visibility);
  run(10, t.instance);
  group.wait();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace sot::nuscenes
