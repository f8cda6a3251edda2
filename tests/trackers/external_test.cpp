// The `external` tracker: the stdlib example client end to end, what is sent (cues, crop, frames,
// environment, working directory, stderr log), and hostile clients: each failure is a
// TrackerError naming the command and the message, quickly, and leaves no process behind.
#include <chrono>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/error.hpp"
#include "tests/support/tracker_scoring.hpp"
#include "src/trackers/external/external_tracker.hpp"
#include "src/trackers/registry.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/trackers/external_support.hpp"
#include "tests/support/input_error.hpp"

namespace {

using namespace sot;
using namespace sot::testing;
using trackers::ExternalParams;
using trackers::ExternalTracker;
using trackers::TrackerError;
using trackers::TrackerStopped;

const std::string kStdlibClient = std::string(SOTBENCH_SOURCE_ROOT) + "/scripts/external_client_stdlib.py";

// Runs init and `frames` track calls on the moving cluster, references = the tracker's results.
std::vector<Box> run_cluster(ExternalTracker& tracker, int frames, int cues = 0) {
  std::vector<Box> out{moving_cluster_box(0)};
  tracker.init(moving_cluster_frame(0, 60, cues), moving_cluster_first());
  for (int t = 1; t <= frames; ++t) out.push_back(tracker.track(moving_cluster_frame(t, 60, cues), out.back()).box);
  return out;
}

class StdlibClient : public ::testing::TestWithParam<std::string> {};

TEST_P(StdlibClient, FollowsTheMovingCluster) {
  if (python3().empty()) GTEST_SKIP() << "python3 not found";
  ExternalParams p;
  p.command = {python3(), kStdlibClient};
  p.point_frame = GetParam();
  pid_t pid = -1;
  {
    ExternalTracker tracker(p);
    const std::vector<Box> boxes = run_cluster(tracker, 6);
    EXPECT_EQ(tracker.client_name(), "centroid-stdlib");
    pid = tracker.client_pid();
    for (int t = 1; t <= 6; ++t) {
      EXPECT_NEAR(boxes[static_cast<std::size_t>(t)].center.x(), moving_cluster_box(t).center.x(), 0.05) << "frame " << t;
      EXPECT_NEAR(boxes[static_cast<std::size_t>(t)].center.y(), 5.0, 0.05) << "frame " << t;
      EXPECT_NEAR(boxes[static_cast<std::size_t>(t)].center.z(), 1.0, 1e-5) << "frame " << t;
    }
    // A second tracklet on the same instance: `end`, then a fresh `init` to the same process.
    const std::vector<Box> again = run_cluster(tracker, 2);
    EXPECT_EQ(tracker.client_pid(), pid);
    EXPECT_NEAR(again[2].center.x(), 11.0, 0.05);
  }
  EXPECT_TRUE(no_children());
  EXPECT_TRUE(group_gone(pid));
}

INSTANTIATE_TEST_SUITE_P(PointFrames, StdlibClient, ::testing::Values("global", "reference"));

// A client that reports what it was sent: centre = (points, cue points, payload bytes / 16), and
// the hello's name = $PROBE_NAME:cwd.
const char* kProbe = R"(
import json, os, struct, sys
I, O = sys.stdin.buffer, sys.stdout.buffer
def send(h): O.write((json.dumps(h) + "\n").encode()); O.flush()
while True:
    line = I.readline()
    if not line: sys.exit(0)
    h = json.loads(line)
    data = I.read(h.get("payload_bytes", 0))
    if h["type"] == "hello":
        sys.stderr.write("probe stderr line\n"); sys.stderr.flush()
        send({"type": "hello", "protocol": 1, "name": os.environ.get("PROBE_NAME", "") + ":" + os.getcwd()})
    elif h["type"] == "init": send({"type": "ready", "seq": h["seq"]})
    elif h["type"] == "track":
        pts = list(struct.iter_unpack("<4f", data))
        cues = sum(1 for p in pts if p[3] == 1.0)
        send({"type": "box", "seq": h["seq"], "center": [h["points"], cues, len(data) / 16], "yaw": 0.0,
              "points_used": len(pts)})
    elif h["type"] == "bye": sys.exit(0)
)";

TEST(External, SendsCuesOnlyWhenAskedAndCropsAroundTheReference) {
  if (python3().empty()) GTEST_SKIP() << "python3 not found";
  ScratchDir dir("external-probe");
  const std::string probe = write_script(dir / "probe.py", kProbe);
  const auto sent = [&](bool send_cues, double crop) {
    ExternalParams p;
    p.command = {python3(), probe};
    p.send_cues = send_cues;
    p.crop_radius_m = crop;
    p.stderr_log = dir / "client.log";
    ExternalTracker tracker(p);
    tracker.init(moving_cluster_frame(0, 60, 7), moving_cluster_first());
    const trackers::TrackOutput out = tracker.track(moving_cluster_frame(0, 60, 7), moving_cluster_box(0));
    EXPECT_EQ(out.points_used, static_cast<int>(out.box.center.x()));
    return out.box.center;
  };
  EXPECT_EQ(sent(true, 0), Eigen::Vector3d(107, 7, 107));   // 60 cluster + 40 ground + 7 cues
  EXPECT_EQ(sent(false, 0), Eigen::Vector3d(100, 0, 100));  // cues left out
  EXPECT_EQ(sent(true, 5.0), Eigen::Vector3d(67, 7, 67));   // the ground ring (8 m away) cropped
  EXPECT_TRUE(no_children());
}

TEST(External, PassesEnvironmentWorkingDirectoryAndStderrLog) {
  if (python3().empty()) GTEST_SKIP() << "python3 not found";
  ScratchDir dir("external-env");
  const std::string probe = write_script(dir / "probe.py", kProbe);
  ExternalParams p;
  p.command = {python3(), probe};
  p.environment = {"PROBE_NAME=probe-7"};
  p.working_directory = dir.str();
  p.stderr_log = dir / "client.log";
  {
    ExternalTracker tracker(p);
    tracker.init(moving_cluster_frame(0), moving_cluster_first());
    EXPECT_EQ(tracker.client_name(), "probe-7:" + std::filesystem::canonical(dir.path()).string());
  }
  std::ifstream log(dir / "client.log");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_EQ(text.str(), "probe stderr line\n");
}

// ---- hostile clients ----------------------------------------------------------------------

// Every hostile client starts with this: answers hello, then runs its body.
const std::string kPrelude = R"(
import json, os, signal, struct, sys, time
I, O = sys.stdin.buffer, sys.stdout.buffer
def recv():
    line = I.readline()
    if not line: sys.exit(0)
    h = json.loads(line); h["_data"] = I.read(h.get("payload_bytes", 0)); return h
def send(h): O.write((json.dumps(h) + "\n").encode()); O.flush()
def raw(b): O.write(b); O.flush()
def ok(h):
    if h["type"] == "init": send({"type": "ready", "seq": h["seq"]})
    else: send({"type": "box", "seq": h["seq"], "center": h["reference"]["center"], "yaw": h["reference"]["yaw"]})
recv(); send({"type": "hello", "protocol": 1, "name": "hostile"})
)";

struct Hostile {
  const char* name;
  std::string body;      // Python after the prelude (or a whole sh script when sh is set)
  std::string expected;  // part of the error message
  bool sh = false;
};

class HostileClient : public ::testing::TestWithParam<Hostile> {};

TEST_P(HostileClient, IsATrackerErrorQuicklyAndLeavesNoProcess) {
  const Hostile& h = GetParam();
  if (!h.sh && python3().empty()) GTEST_SKIP() << "python3 not found";
  ScratchDir dir("external-hostile");
  const std::string script = write_script(dir / (std::string(h.name) + (h.sh ? ".sh" : ".py")), h.sh ? h.body : kPrelude + h.body);
  ExternalParams p;
  p.command = h.sh ? std::vector<std::string>{"/bin/sh", script} : std::vector<std::string>{python3(), script};
  p.timeout_s = 0.5;
  p.startup_timeout_s = h.sh ? 1.0 : 30.0;  // Python may start slowly on a loaded machine
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = -1;
  std::string message;
  {
    ExternalTracker tracker(p);
    try {
      run_cluster(tracker, 3);
      ADD_FAILURE() << "no error";
    } catch (const TrackerError& e) {
      message = e.what();
    }
    pid = tracker.client_pid();
    EXPECT_TRUE(no_children()) << "the failed client is reaped at once";
    // Every later call gives the same error.
    try {
      tracker.track(moving_cluster_frame(4), moving_cluster_box(3));
      ADD_FAILURE() << "no error after a failure";
    } catch (const TrackerError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(message.find("external tracker \""), std::string::npos) << message;
  EXPECT_NE(message.find(script), std::string::npos) << "names the command: " << message;
  EXPECT_NE(message.find(h.expected), std::string::npos) << message;
  EXPECT_LT(seconds, 10.0) << message;  // the clients would hang for 30 s or more
  EXPECT_TRUE(no_children());
  EXPECT_TRUE(group_gone(pid)) << "grandchildren killed too";
}

const std::string kFloodLine = "raw(b'x' * (2 << 20))\ntime.sleep(30)\n";

INSTANTIATE_TEST_SUITE_P(
    Faults, HostileClient,
    ::testing::Values(
        Hostile{"crash_at_init", "recv(); sys.exit(3)\n", "init: the client closed its output (end of file) instead of replying (client process exited with status 3)"},
        Hostile{"crash_mid_tracklet", "ok(recv()); ok(recv()); recv(); os.kill(os.getpid(), signal.SIGSEGV)\n",
                "track (seq 3): the client closed its output (end of file) instead of replying (client process killed by signal 11 (SIGSEGV))"},
        Hostile{"sleep_forever", "recv(); time.sleep(1000)\n", "init: the client did not reply within 0.5 s (timeout_s)"},
        Hostile{"sleep_in_a_grandchild",
                "read hello\necho '{\"type\":\"hello\",\"protocol\":1}'\nsleep 1000\n", "did not reply within 0.5 s", true},
        Hostile{"garbage_line", "recv(); raw(b'this is not json\\n')\n", "malformed JSON in the reply to init (seq 1) \"this is not json\""},
        Hostile{"not_an_object", "recv(); raw(b'[1, 2]\\n')\n", "reply to init (seq 1): wrong type: expected an object, got an array"},
        Hostile{"nan", "ok(recv()); recv(); raw(b'{\"type\":\"box\",\"seq\":2,\"center\":[NaN,0,0],\"yaw\":0}\\n')\n", "malformed JSON"},
        Hostile{"huge_number", "ok(recv()); recv(); raw(b'{\"type\":\"box\",\"seq\":2,\"center\":[1e999,0,0],\"yaw\":0}\\n')\n",
                "malformed JSON"},
        Hostile{"wrong_types", "ok(recv()); h = recv(); send({'type': 'box', 'seq': h['seq'], 'center': 'here', 'yaw': 0})\n",
                "reply to track (seq 2): center"},
        Hostile{"unknown_field", "ok(recv()); h = recv(); send({'type': 'box', 'seq': h['seq'], 'center': [0, 0, 0], 'yaw': 0, 'sise': 1})\n",
                "unknown key 'sise'"},
        Hostile{"no_rotation", "ok(recv()); h = recv(); send({'type': 'box', 'seq': h['seq'], 'center': [0, 0, 0]})\n",
                "exactly one of \"yaw\" and \"rotation\""},
        Hostile{"bad_quaternion", "ok(recv()); h = recv(); send({'type': 'box', 'seq': h['seq'], 'center': [0, 0, 0], 'rotation': [2, 0, 0, 0]})\n",
                "rotation: not a unit quaternion"},
        Hostile{"wrong_message_type", "ok(recv()); h = recv(); send({'type': 'ready', 'seq': h['seq']})\n",
                "has type \"ready\", expected \"box\""},
        Hostile{"out_of_order", "ok(recv()); h = recv(); send({'type': 'box', 'seq': h['seq'] + 1, 'center': [0, 0, 0], 'yaw': 0})\n",
                "has seq 3, expected 2 (out of order)"},
        Hostile{"short_payload",
                "ok(recv()); h = recv(); raw(('{\"type\":\"box\",\"seq\":%d,\"center\":[0,0,0],\"yaw\":0,\"payload_bytes\":%d}\\n' % (h['seq'], 4 * h['points'])).encode() + b'ab'); time.sleep(30)\n",
                "sent 2 of the 400 payload bytes its header announced within 0.5 s"},
        Hostile{"payload_of_the_wrong_length",
                "ok(recv()); h = recv(); raw(b'{\"type\":\"box\",\"seq\":2,\"center\":[0,0,0],\"yaw\":0,\"payload_bytes\":8}\\n' + bytes(8))\n",
                "a score payload must hold one float32 per point sent: 100 x 4 = 400 bytes, got 8"},
        Hostile{"score_out_of_range",
                "ok(recv()); h = recv(); raw(b'{\"type\":\"box\",\"seq\":2,\"center\":[0,0,0],\"yaw\":0,\"payload_bytes\":400}\\n' + struct.pack('<f', 7.0) * 100)\n",
                "score 0 is not in 0..1"},
        Hostile{"huge_line", "recv()\n" + kFloodLine, "wrote a line longer than 1048576 bytes"},
        Hostile{"points_used_too_big", "ok(recv()); h = recv(); send({'type': 'box', 'seq': h['seq'], 'center': [0, 0, 0], 'yaw': 0, 'points_used': 101})\n",
                "points_used"},
        Hostile{"reports_an_error", "recv(); send({'type': 'error', 'message': 'model weights not found'})\n",
                "the client reported an error in its reply to init (seq 1): \"model weights not found\""},
        Hostile{"exits_without_reading", "sys.exit(0)\n", "init: the client closed its"},
        Hostile{"wrong_protocol", "#!/bin/sh\nread hello\necho '{\"type\":\"hello\",\"protocol\":2}'\ncat >/dev/null\n",
                "the client speaks protocol 2, this sotbench speaks 1", true},
        Hostile{"silent_at_hello", "#!/bin/sh\nsleep 1000\n", "hello: the client did not reply within 1 s (startup_timeout_s)", true}),
    [](const ::testing::TestParamInfo<Hostile>& param_info) { return std::string(param_info.param.name); });

// A client that exits without reading while we write more than a pipe holds: EPIPE, and no
// SIGPIPE kills this process.
TEST(External, AWriteToAClientThatExitedIsAnErrorNotASignal) {
  ScratchDir dir("external-sigpipe");
  const std::string script = write_script(dir / "quits.sh", "#!/bin/sh\nread hello\necho '{\"type\":\"hello\",\"protocol\":1}'\nexit 0\n");
  ExternalParams p;
  p.command = {"/bin/sh", script};
  p.timeout_s = 5.0;
  ExternalTracker tracker(p);
  try {
    tracker.init(moving_cluster_frame(0, 40000), moving_cluster_first());  // 640 kB of points
    FAIL() << "no error";
  } catch (const TrackerError& e) {
    EXPECT_NE(std::string(e.what()).find("init: the client closed its input (client process exited with status 0)"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(no_children());
}

// A client ended by SIGTERM (what a scheduler sends to every process of a job it stops or
// requeues) is no failure of the tracklet: TrackerStopped, which the runner does not record. One
// that crashes (SIGSEGV) stays a TrackerError, recorded with the tracklet.
TEST(External, AClientStoppedFromOutsideIsNoTrackletFailure) {
  ScratchDir dir("external-stopped");
  for (const auto& [signal_name, stopped] : {std::pair{"TERM", true}, std::pair{"HUP", true}, std::pair{"SEGV", false}}) {
    const std::string script = write_script(dir / (std::string(signal_name) + ".sh"),
                                            std::string("#!/bin/sh\nread hello\nkill -") + signal_name + " $$\nsleep 10\n");
    ExternalParams p;
    p.command = {"/bin/sh", script};
    p.timeout_s = 5.0;
    ExternalTracker tracker(p);
    try {
      tracker.init(moving_cluster_frame(0), moving_cluster_first());
      ADD_FAILURE() << signal_name << ": no error";
    } catch (const TrackerStopped& e) {
      EXPECT_TRUE(stopped) << signal_name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("stopped from outside the run"), std::string::npos) << e.what();
    } catch (const TrackerError& e) {
      EXPECT_FALSE(stopped) << signal_name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("SIGSEGV"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(no_children());
  }
}

TEST(External, AClientThatCannotStartIsATrackerError) {
  ScratchDir dir("external-nostart");
  const std::string script = write_script(dir / "client.sh", "#!/bin/sh\nexit 0\n");
  ::chmod(script.c_str(), 0644);  // found by the parameter check when executable; not any more
  ExternalParams p;
  p.command = {script};
  ExternalTracker tracker(p);
  try {
    tracker.init(moving_cluster_frame(0), moving_cluster_first());
    FAIL() << "no error";
  } catch (const TrackerError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start the program: Permission denied"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(no_children());
}

// ---- parameters ---------------------------------------------------------------------------

std::string param_error(const nlohmann::json& j) {
  return sot::testing::input_error_of([&] { trackers::external_params_schema().read(j, "exp.json"); });
}

TEST(ExternalParams, BadValuesAreInputErrorsNamingTheKey) {
  EXPECT_NE(param_error(nlohmann::json::object()).find("missing field \"command\""), std::string::npos);
  EXPECT_NE(param_error({{"command", nlohmann::json::array()}}).find("command"), std::string::npos);
  EXPECT_NE(param_error({{"command", "sh"}}).find("command"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"no-such-program-sotbench"}}}).find("no executable program \"no-such-program-sotbench\" in PATH"),
            std::string::npos);
  EXPECT_NE(param_error({{"command", {"/etc"}}}).find("no executable program \"/etc\""), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"timeout_s", 0}}).find("timeout_s"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"timeout_s", "1"}}).find("timeout_s"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"timeout_s", 1e300}}).find("timeout_s"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"point_frame", "lidar"}}).find("point_frame"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"environment", {"NOEQUALS"}}}).find("expected NAME=VALUE"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"environment", {"1X=2"}}}).find("expected NAME=VALUE"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"working_directory", "/no/such/folder"}}).find("working_directory: not a folder"),
            std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"stderr_log", "/tmp"}}).find("stderr_log: is a folder"), std::string::npos);
  // a log whose folder is missing made every tracklet fail with "cannot start the program"
  EXPECT_NE(param_error({{"command", {"sh"}}, {"stderr_log", "/no/such/folder/client.log"}}).find("stderr_log: its folder \"/no/such/folder\" does not exist"),
            std::string::npos);
  EXPECT_EQ(param_error({{"command", {"sh"}}, {"stderr_log", "client.log"}}), sot::testing::kNoError);  // the current folder
  EXPECT_NE(param_error({{"command", {"sh"}}, {"crop_radius_m", -1}}).find("crop_radius_m"), std::string::npos);
  EXPECT_NE(param_error({{"command", {"sh"}}, {"timeout", 1}}).find("unknown key 'timeout' (did you mean 'timeout_s'?)"),
            std::string::npos);
  EXPECT_EQ(param_error({{"command", {"sh", "-c", "true"}}, {"environment", {"A_1=x=y"}}}), sot::testing::kNoError);
}

TEST(ExternalParams, RegisteredWithDefaults) {
  trackers::register_builtin_trackers();
  const trackers::TrackerSpec& spec = trackers::registry().at("external");
  EXPECT_TRUE(spec.uses_points);
  const nlohmann::json normalised = spec.normalise({{"command", {"sh"}}}, "exp.json");
  EXPECT_EQ(normalised.at("timeout_s"), 10.0);
  EXPECT_EQ(normalised.at("point_frame"), "global");
  EXPECT_EQ(normalised.at("send_cues"), true);
  EXPECT_NE(spec.describe().dump().find("startup_timeout_s"), std::string::npos);
}

}  // namespace

namespace {

// The PyTorch example client (needs python3-torch): plumbing end to end, the scores payload
// counted as points_used, and its refusal of the global frame.
TEST(TorchClient, FollowsTheMovingClusterInTheReferenceFrame) {
  if (python3_with_torch().empty()) GTEST_SKIP() << "no python3 with torch (Debian: apt-get install python3-torch)";
  ExternalParams p;
  p.command = {python3_with_torch(), std::string(SOTBENCH_SOURCE_ROOT) + "/scripts/external_client_torch.py"};
  p.point_frame = "reference";
  pid_t pid = -1;
  {
    ExternalTracker tracker(p);
    std::vector<Box> boxes{moving_cluster_box(0)};
    tracker.init(moving_cluster_frame(0), moving_cluster_first());
    for (int t = 1; t <= 4; ++t) {
      const trackers::TrackOutput out = tracker.track(moving_cluster_frame(t), boxes.back());
      EXPECT_FALSE(out.fallback);
      EXPECT_GT(out.points_used, 0);   // points with score >= 0.5 from the payload
      EXPECT_LE(out.points_used, 60);  // never a ground point far outside
      boxes.push_back(out.box);
      EXPECT_NEAR(out.box.center.x(), moving_cluster_box(t).center.x(), 0.1) << "frame " << t;
      EXPECT_NEAR(out.box.center.y(), 5.0, 0.1) << "frame " << t;
    }
    EXPECT_EQ(tracker.client_name(), "tiny-pointnet-torch");
    pid = tracker.client_pid();
  }
  EXPECT_TRUE(no_children());
  EXPECT_TRUE(group_gone(pid));

  p.point_frame = "global";
  ExternalTracker refuses(p);
  try {
    refuses.init(moving_cluster_frame(0), moving_cluster_first());
    FAIL() << "no error";
  } catch (const TrackerError& e) {
    EXPECT_NE(std::string(e.what()).find("needs \\\"point_frame\\\": \\\"reference\\\""), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

// The stdlib client through the runner's inner loop on every Car tracklet of the tiny preset:
// a finite box for every frame, the same boxes on a second run (determinism), and a smaller
// mean centre error than keeping the first box (the cars of tiny have few points, so only a
// little smaller).
TEST(StdlibClientOnTiny, FollowsTheCarsDeterministically) {
  if (python3().empty()) GTEST_SKIP() << "python3 not found";
  const nuscenes::Dataset d = nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny");
  const contracts::TrackletSet set = nuscenes::build_tracklets(d, {"all", {}}, {"Car"});
  ASSERT_GE(set.tracklets.size(), 2u);
  ExternalParams p;
  p.command = {python3(), kStdlibClient};
  p.crop_radius_m = 20.0;
  const auto run_all = [&](std::size_t tracklets) {
    std::vector<Box> boxes;
    ExternalTracker tracker(p);  // one process for every tracklet (init after end)
    for (std::size_t j = 0; j < tracklets; ++j) {
      const contracts::Tracklet& t = set.tracklets[j];
      for (const runner::FrameResult& f : sot::testing::track_tracklet(d, t, tracker).frames) {
        boxes.push_back(f.output.box);
      }
    }
    return boxes;
  };
  const std::vector<Box> first = run_all(set.tracklets.size()), second = run_all(2);  // second: a determinism check
  ASSERT_LE(second.size(), first.size());
  double err = 0, err_static = 0;
  std::size_t k = 0, frames = 0;
  for (const contracts::Tracklet& t : set.tracklets) {
    for (std::size_t i = 0; i < t.frames.size(); ++i, ++k) {
      ASSERT_TRUE(first[k].is_valid());
      if (k < second.size()) {
        EXPECT_EQ(first[k].center, second[k].center);
      }
      if (i == 0) continue;
      err += (first[k].center - t.frames[i].gt_box.center).head<2>().norm();
      err_static += (t.frames[0].gt_box.center - t.frames[i].gt_box.center).head<2>().norm();
      ++frames;
    }
  }
  ASSERT_GT(frames, 0u);
  std::printf("stdlib client on %zu Car tracklets of tiny, %zu frames: mean centre error %.3f m, first box kept %.3f m\n",
              set.tracklets.size(), frames, err / static_cast<double>(frames), err_static / static_cast<double>(frames));
  EXPECT_LT(err, err_static);  // 1.95 m against 2.24 m (a centroid on 5-40 points per car)
  EXPECT_TRUE(no_children());
}

}  // namespace
