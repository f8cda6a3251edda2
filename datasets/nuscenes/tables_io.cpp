// load_tables: every table of a version folder, each read in chunks of whole records
// (json_chunks) that are parsed in parallel (tables_parse) and appended in file order.
#include "datasets/nuscenes/tables_io.hpp"

#include <sys/mman.h>
#include <sys/stat.h>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "datasets/nuscenes/json_chunks.hpp"
#include "datasets/nuscenes/tables_parse.hpp"
#include "src/core/error.hpp"

namespace sot::nuscenes {
namespace {

using Parsers = tbb::enumerable_thread_specific<detail::ChunkParser>;

template <class Record>
struct Work {
  json::RecordChunk chunk;
  Record* out = nullptr;         ///< where the chunk's records go (inside the table's vector)
  std::vector<Record> overflow;  ///< used instead when the table outgrew its size bound
  std::optional<detail::RecordError> error;
};

/// Asks for transparent huge pages on a large buffer (fewer page faults while it is filled).
void advise_huge_pages(void* data, std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (bytes < 4 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

template <class Record>
void load_table(const std::filesystem::path& dir, std::vector<Record>& out, bool optional,
                const LoadOptions& options, Parsers& parsers, std::size_t in_flight) {
  const std::string file = (dir / (std::string(detail::table_name<Record>()) + ".json")).string();
  out.clear();
  if (optional) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0 && errno == ENOENT) return;  // attribute / visibility
  }
  json::RecordChunker chunker(file, options.chunk_bytes);
  // A valid record is never shorter than min_record_bytes, so this bounds the record count: the
  // vector never moves while chunks are parsed into it in parallel, and its untouched capacity
  // costs address space only. A file that breaks the bound holds an invalid record (see below).
  out.reserve(chunker.file_size() / detail::min_record_bytes<Record>() + 1);
  advise_huge_pages(out.data(), out.capacity() * sizeof(Record));
  Record* const storage = out.data();

  // The pipeline passes raw pointers into a pool owned here: when a filter throws, oneTBB
  // cancels the pipeline without destroying the items still in flight between filters (seen as
  // an intermittent leak under AddressSanitizer with shared_ptr items), so nothing in flight
  // may own memory. At most in_flight items are live, so the pool stays that small.
  using WorkPtr = Work<Record>*;
  std::vector<std::unique_ptr<Work<Record>>> owned;
  std::vector<WorkPtr> free_list;
  std::mutex pool_mutex;
  const auto release = [&](WorkPtr work) {
    work->out = nullptr;
    work->overflow.clear();
    work->error.reset();
    std::lock_guard<std::mutex> lock(pool_mutex);
    free_list.push_back(work);
  };
  bool finished = false;
  tbb::parallel_pipeline(
      in_flight,
      tbb::make_filter<void, WorkPtr>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& control) -> WorkPtr {
            WorkPtr work = nullptr;
            {
              std::lock_guard<std::mutex> lock(pool_mutex);
              if (!free_list.empty()) {
                work = free_list.back();
                free_list.pop_back();
              } else {
                owned.push_back(std::make_unique<Work<Record>>());
                work = owned.back().get();
              }
            }
            if (finished || !chunker.next(work->chunk)) {
              release(work);
              control.stop();
              return nullptr;
            }
            finished = work->chunk.trailing_error.has_value();
            const std::size_t count = work->chunk.count();
            if (out.size() + count <= out.capacity()) {
              work->out = storage + out.size();
              out.resize(out.size() + count);  // within capacity: no reallocation
            } else {
              work->overflow.resize(count);  // surely holds a bad record; nothing follows it
              work->out = work->overflow.data();
              finished = true;
            }
            return work;
          }) &
          tbb::make_filter<WorkPtr, WorkPtr>(tbb::filter_mode::parallel,
                                             [&](WorkPtr work) {
                                               work->error = parsers.local().parse(work->chunk, work->out);
                                               chunker.recycle(work->chunk);
                                               return work;
                                             }) &
          tbb::make_filter<WorkPtr, void>(tbb::filter_mode::serial_in_order, [&](WorkPtr work) {
            // Errors surface here, in file order, whatever the thread count.
            if (work->error) throw InputError(file, work->error->where(), work->error->problem);
            for (Record& r : work->overflow) out.push_back(std::move(r));  // every earlier chunk is done
            if (work->chunk.trailing_error) throw *work->chunk.trailing_error;
            release(work);
          }));
}

}  // namespace

Tables load_tables(const std::string& dataroot, const std::string& version, const LoadOptions& options) {
  const std::filesystem::path dir = std::filesystem::path(dataroot) / version;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(dir.string(), "", "table folder not found (expected <dataroot>/<version>/ with the devkit's .json tables)");
  }
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  Tables t;
  arena.execute([&] {
    Parsers parsers;
    const std::size_t in_flight = 2 * static_cast<std::size_t>(threads);
    constexpr int kTables = 12;
    std::exception_ptr errors[kTables];
    tbb::task_group group;
    const auto run = [&](int slot, auto& table, bool optional) {
      group.run([&, slot, optional] {
        try {
          load_table(dir, table, optional, options, parsers, in_flight);
        } catch (...) {
          errors[slot] = std::current_exception();
        }
      });
    };
    // Largest first; errors are reported in the order of the Tables struct.
    run(6, t.sample_data, false);
    run(5, t.ego_pose, false);
    run(11, t.sample_annotation, false);
    run(10, t.instance, false);
    run(2, t.sample, false);
    run(0, t.log, false);
    run(1, t.scene, false);
    run(3, t.sensor, false);
    run(4, t.calibrated_sensor, false);
    run(7, t.category, false);
    run(8, t.attribute, true);
    run(9, t.visibility, true);
    group.wait();
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    resolve_links(t, dir.string());
    check_tables(t, dir.string());
  });
  return t;
}

}  // namespace sot::nuscenes
