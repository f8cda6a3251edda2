#pragma once
// Reading and writing the devkit-format tables of one version folder (`<dataroot>/<version>/*.json`).
#include <cstddef>
#include <string>

#include "datasets/nuscenes/records.hpp"

namespace sot::nuscenes {

struct LoadOptions {
  int threads = 0;  ///< tables parsed in parallel; 0 = all hardware threads
  /// Bytes read per parse chunk (a chunk always holds at least one whole record, so tiny
  /// values are valid and only slower; tests use them to move chunk boundaries around) [bytes]
  std::size_t chunk_bytes = std::size_t{4} << 20;
};

/// Loads every table of `<dataroot>/<version>/` and resolves every link to an index.
/// Throws InputError naming the table file, the record token and the field for a missing table
/// (attribute and visibility are optional), a malformed file, a missing field, a wrong type, a
/// malformed token or a dangling link.
Tables load_tables(const std::string& dataroot, const std::string& version, const LoadOptions& options = {});

/// Resolves every token link of `tables` into the `*_index` fields (used by load_tables; also for
/// tables built in memory). Throws InputError on a dangling or duplicate token.
void resolve_links(Tables& tables, const std::string& table_dir = "");

/// Checks the rules of consistent tables whose links are resolved (used by load_tables): counts
/// >= 0; prev mirrors next (sample, sample_data, sample_annotation); every rotation (ego_pose,
/// calibrated_sensor, sample_annotation) a unit quaternion; scene and category names unique;
/// sample_data filenames relative and inside the dataroot; each scene's chain first_sample ->
/// next holds exactly the samples naming it and ends at last_sample with nbr_samples samples;
/// each instance's chain first_annotation -> next holds exactly the annotations naming it, one
/// per sample, and ends at last_annotation with nbr_annotations annotations. Throws InputError
/// naming the table file, the record token and the field.
void check_tables(const Tables& tables, const std::string& table_dir = "");

/// Writes every table to `<dataroot>/<version>/<table>.json` in the devkit layout, each file
/// atomically. Only tokens are written (indices are derived). A round trip write -> load gives
/// back equal records.
void write_tables(const Tables& tables, const std::string& dataroot, const std::string& version);

}  // namespace sot::nuscenes
