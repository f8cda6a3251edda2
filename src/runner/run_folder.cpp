#include "src/runner/run_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/core/content_hash.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/trackers/registry.hpp"

namespace sot::runner {

namespace fs = std::filesystem;

Shard Shard::parse(const std::string& text, const std::string& option) {
  const auto fail = [&] {
    throw InputError("", option, "expected i/N with 0 <= i < N <= 100000 (e.g. 0/4), got " + quote_for_error(text));
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) fail();
  const auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6) fail();
    for (const char c : part)
      if (c < '0' || c > '9') fail();
    return std::stoi(part);
  };
  Shard s;
  s.index = number(text.substr(0, slash));
  s.count = number(text.substr(slash + 1));
  if (s.count < 1 || s.count > 100000 || s.index >= s.count) fail();
  return s;
}

nlohmann::json to_json(const Failure& f) {
  return {{"index", f.index}, {"tracklet", f.tracklet}, {"category", f.category}, {"run", f.run}, {"frame", f.frame},
          {"message", f.message}};
}

Failure failure_from_json(const nlohmann::json& j, const std::string& file) {
  const params::Value v(j, file);
  v.allow_only({"index", "tracklet", "category", "run", "frame", "message"});
  Failure f;
  f.index = v.get<std::size_t>("index");
  f.tracklet = v.get<std::string>("tracklet");
  f.category = v.get<std::string>("category");
  f.run = v.get<std::string>("run");
  f.frame = v.get<long>("frame");
  f.message = v.get<std::string>("message");
  return f;
}

nlohmann::json input_hashes(const ExperimentConfig& config) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < config.trackers.size(); ++i) {
    const TrackerRun& run = config.trackers[i];
    for (const auto& [key, path] : trackers::registry().at(run.name).named_files(run.params)) {
      if (path.empty()) continue;
      ContentHash h;
      h.add_string(read_file(path));
      out["trackers[" + std::to_string(i) + "].params." + key] = {{"file", path}, {"hash", h.digest().hex()}};
    }
  }
  return out;
}

nlohmann::json run_header(const nlohmann::json& config, const std::vector<std::string>& fingerprint, std::size_t tracklets,
                          const Shard& shard, const nlohmann::json& inputs) {
  nlohmann::json c = config;
  c.erase("output");
  return {{"sotbench_run", 1}, {"config", c},         {"fingerprint", fingerprint},
          {"tracklets", tracklets}, {"shard", shard.text()}, {"inputs", inputs}};
}

namespace {

std::string header_path(const std::string& dir) { return (fs::path(dir) / "run.json").string(); }

/// When two run headers differ in an input file's bytes only, the error naming that file.
void throw_if_an_input_changed(const nlohmann::json& recorded, const nlohmann::json& now, const std::string& recorded_in,
                               const std::string& doing) {
  nlohmann::json a = recorded, b = now;
  const nlohmann::json ia = a.value("inputs", nlohmann::json::object()), ib = b.value("inputs", nlohmann::json::object());
  a.erase("inputs");
  b.erase("inputs");
  if (a != b || ia == ib) return;
  for (const auto& [key, value] : ib.items()) {
    if (ia.contains(key) && ia[key] == value) continue;
    const std::string file = value.value("file", "");
    throw InputError(file, key,
                     "its bytes differ from those " + recorded_in + " records (hash " +
                         (ia.contains(key) ? ia[key].value("hash", "?") : std::string("none")) + ", now " + value.value("hash", "?") +
                         "): " + doing + " would mix predictions of two different inputs");
  }
  throw InputError(recorded_in, "inputs", "records an input file the config no longer names: " + doing + " would mix two runs");
}

}  // namespace

nlohmann::json read_run_header(const std::string& dir) {
  const std::string path = header_path(dir);
  if (!fs::exists(fs::path(dir))) throw InputError(dir, "", "no such run folder");
  if (!fs::is_directory(fs::path(dir))) throw InputError(dir, "", "is not a folder (expected a run folder)");
  if (!fs::exists(path)) throw InputError(path, "", "missing: not a run folder of `sotbench run`");
  nlohmann::json j = params::load(path);
  const params::Value v(j, path);
  v.allow_only({"sotbench_run", "config", "fingerprint", "tracklets", "shard", "inputs"});
  if (v.get<int>("sotbench_run") != 1) v.fail_at("sotbench_run", "unknown run folder format");
  // The config as run must read back (a hand-edited run.json is caught here, not half-way).
  (void)read_experiment_config(v.at("config").json(), path + " (config)");
  (void)v.get<std::vector<std::string>>("fingerprint");
  (void)v.get<std::size_t>("tracklets");
  (void)Shard::parse(v.get<std::string>("shard"), path + ": shard");
  return j;
}

void prepare_run_folder(const std::string& dir, const nlohmann::json& header, bool resume, std::string_view when_not_empty) {
  if (dir.empty()) throw InputError("", "run folder", "the name is empty");
  const fs::path p(dir);
  std::error_code ec;
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) throw InputError(dir, "", "is not a folder (expected the run's output folder)");
  const bool empty = !fs::exists(p, ec) || fs::is_empty(p, ec);
  if (!empty) {
    if (!resume)
      throw InputError(dir, "", "is not empty (" + std::string(when_not_empty) + ")");
    const nlohmann::json existing = read_run_header(dir);
    throw_if_an_input_changed(existing, header, header_path(dir), "resuming");
    if (existing != header)
      throw InputError(header_path(dir), "", "holds another run (its config, data, fingerprint or shard differ): cannot resume it with this one");
    // What a SIGKILL left half-written: a part, or predictions.jsonl / failures.json being assembled.
    remove_dead_temporaries((p / "parts").string());
    remove_dead_temporaries(dir);
    fs::create_directories(p / "parts", ec);
    return;
  }
  fs::create_directories(p / "parts", ec);
  if (ec) throw InputError(dir, "", "cannot create the folder: " + ec.message());
  write_file_atomically(header_path(dir), header.dump(2) + "\n");
}

std::string part_path(const std::string& dir, std::size_t tracklet) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.jsonl", tracklet);
  return (fs::path(dir) / "parts" / name).string();
}

bool has_part(const std::string& dir, std::size_t tracklet) { return fs::is_regular_file(part_path(dir, tracklet)); }

namespace {

std::string records_checksum(std::string_view records) {
  ContentHash h;
  h.add_bytes(records);
  return h.digest().hex();
}

}  // namespace

void write_part(const std::string& dir, std::size_t tracklet, const std::string& token, const std::vector<Failure>& failures,
                const std::string& records) {
  nlohmann::json head = {{"tracklet", token}, {"index", tracklet}, {"failures", nlohmann::json::array()}};
  for (const Failure& f : failures) head["failures"].push_back(to_json(f));
  head["records"] = std::count(records.begin(), records.end(), '\n');
  head["checksum"] = records_checksum(records);
  write_file_atomically(part_path(dir, tracklet), head.dump() + "\n" + records);
}

Part read_part(const std::string& dir, std::size_t tracklet) {
  const std::string path = part_path(dir, tracklet);
  if (!fs::exists(path)) throw InputError(path, "", "missing: tracklet " + std::to_string(tracklet) + " did not finish");
  std::string text = read_file(path);
  if (text.empty()) throw InputError(path, "", "is empty (a write that did not reach the disk?)");
  const auto eol = text.find('\n');
  if (eol == std::string::npos) throw InputError(path, "line 1", "no header line");
  const nlohmann::json head = params::parse(std::string_view(text).substr(0, eol), path);
  const params::Value v(head, path);
  v.allow_only({"tracklet", "index", "failures", "records", "checksum"});
  if (v.get<std::size_t>("index") != tracklet) v.fail_at("index", "does not match the file name");
  (void)v.get<std::string>("tracklet");
  Part part;
  for (const params::Value& f : v.at("failures").elements()) part.failures.push_back(failure_from_json(f.json(), path));
  part.records = text.substr(eol + 1);
  part.count = static_cast<long>(std::count(part.records.begin(), part.records.end(), '\n'));
  if (!part.records.empty() && part.records.back() != '\n') throw InputError(path, "", "its last record line is cut short");
  const long expected = v.get<long>("records");
  if (part.count != expected)
    throw InputError(path, "records", "the header says " + std::to_string(expected) + " records, the file holds " + std::to_string(part.count));
  if (records_checksum(part.records) != v.get<std::string>("checksum"))
    throw InputError(path, "checksum", "the records differ from the header's checksum (the file was changed after it was written)");
  return part;
}

std::string part_problem(const std::string& dir, std::size_t tracklet) {
  try {
    (void)read_part(dir, tracklet);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

Assembled assemble(const std::string& dir, const std::vector<std::size_t>& tracklets, const std::vector<std::string>& part_dir_of) {
  Assembled out;
  std::string predictions;
  nlohmann::json failures = nlohmann::json::array();
  for (std::size_t k = 0; k < tracklets.size(); ++k) {
    const Part part = read_part(part_dir_of[k], tracklets[k]);
    for (const Failure& f : part.failures) {
      out.failures.push_back(f);
      failures.push_back(to_json(f));
    }
    out.records += part.count;
    predictions.append(part.records);
  }
  out.predictions = (fs::path(dir) / "predictions.jsonl").string();
  out.failures_file = (fs::path(dir) / "failures.json").string();
  write_file_atomically(out.predictions, predictions);
  const nlohmann::json summary = {{"failed", out.failures.size()},
                                  {"scoring", "the frames of a failed tracklet x run have no records and are scored as overlap 0 / "
                                              "error infinity (the engine's allow_missing)"},
                                  {"failures", failures}};
  write_file_atomically(out.failures_file, summary.dump(2) + "\n");
  return out;
}

Assembled merge_shards(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw InputError("", "DIR", "no shard folders given");
  // Two shards belong to one run when everything but the shard, the output and the dataroot agrees.
  const auto comparable = [](nlohmann::json h) {
    h.erase("shard");
    h["config"]["dataset"].erase("dataroot");
    return h;
  };
  std::vector<nlohmann::json> headers;
  for (const std::string& d : dirs) headers.push_back(read_run_header(d));
  const int count = Shard::parse(headers[0]["shard"].get<std::string>()).count;
  std::vector<int> dir_of_shard(static_cast<std::size_t>(count), -1);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    throw_if_an_input_changed(comparable(headers[0]), comparable(headers[i]), header_path(dirs[0]), "merging " + header_path(dirs[i]));
    if (comparable(headers[i]) != comparable(headers[0]))
      throw InputError(header_path(dirs[i]), "", "belongs to another run than " + header_path(dirs[0]) + " (config, data or fingerprint differ)");
    const Shard s = Shard::parse(headers[i]["shard"].get<std::string>());
    if (s.count != count)
      throw InputError(header_path(dirs[i]), "shard", "is " + s.text() + " but " + header_path(dirs[0]) + " has " + std::to_string(count) + " shards");
    if (dir_of_shard[static_cast<std::size_t>(s.index)] != -1)
      throw InputError(header_path(dirs[i]), "shard", "shard " + s.text() + " given twice (also " + dirs[static_cast<std::size_t>(dir_of_shard[static_cast<std::size_t>(s.index)])] + ")");
    dir_of_shard[static_cast<std::size_t>(s.index)] = static_cast<int>(i);
  }
  std::string missing;
  for (int s = 0; s < count; ++s)
    if (dir_of_shard[static_cast<std::size_t>(s)] == -1) missing += (missing.empty() ? "" : ", ") + std::to_string(s) + "/" + std::to_string(count);
  if (!missing.empty()) throw InputError("", "DIR", "shards missing: " + missing);

  const std::size_t tracklets = headers[0]["tracklets"].get<std::size_t>();
  nlohmann::json single = headers[0];
  single["shard"] = Shard{}.text();
  std::vector<std::size_t> all(tracklets);
  std::vector<std::string> part_dirs(tracklets);
  for (std::size_t t = 0; t < tracklets; ++t) {
    all[t] = t;
    part_dirs[t] = dirs[static_cast<std::size_t>(dir_of_shard[t % static_cast<std::size_t>(count)])];
  }
  for (std::size_t t = 0; t < tracklets; ++t) {
    const std::string problem = part_problem(part_dirs[t], t);
    if (!problem.empty())
      throw UnsoundShardError("", "", problem + ": shard " + std::to_string(t % static_cast<std::size_t>(count)) + "/" +
                                          std::to_string(count) + " has no sound part for tracklet " + std::to_string(t));
  }
  prepare_run_folder(out, single, false, "merge writes into a new or empty folder");  // merge has no resume
  for (std::size_t t = 0; t < tracklets; ++t) write_file_atomically(part_path(out, t), read_file(part_path(part_dirs[t], t)));
  return assemble(out, all, std::vector<std::string>(tracklets, out));
}

}  // namespace sot::runner
