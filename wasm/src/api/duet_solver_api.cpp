// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/duet_solver_api.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>

#ifdef __EMSCRIPTEN__
#include <emscripten/heap.h>
#include <emscripten/threading.h>
#endif

#include "api/measured_report.h"
#include "api/solver_codec.h"
#include "solver/keyframes.h"
#include "solver/retarget.h"
#include "solver/targets.h"

namespace {

// The last failure's message, per calling thread, in a plain array: a thread_local std::string is
// built on first use, and clang 14 with WASM exceptions compiles that first use in a catch to a trap.
struct LastError {
  char text[1024] = {};
  LastError& operator=(const std::string& m) {
    std::snprintf(text, sizeof text, "%s", m.c_str());
    return *this;
  }
  const char* c_str() const { return text; }
};
thread_local LastError lastError;

// What a failed allocation means to the user: the clip does not fit in the engine's memory.
std::string tooLarge(int frames, int vertices) {
  std::string m = "the scene is too large for the solver's memory";
  if (frames > 0) m += " (" + std::to_string(frames) + " frames x " + std::to_string(vertices) + " vertices)";
  return m + ": use a shorter range (--start/--end) or a lower frame rate";
}
std::string tooLarge(const duet::SceneInput& s) { return tooLarge(s.frames, s.vertices); }

// What a failure caught on another thread says, told on the thread that calls the API: its typed
// catches are then the module's only ones, which WASM exceptions need (wasm/CMakeLists.txt).
std::string failureMessage(const std::exception_ptr& failure, const duet::SceneInput& s) {
  try {
    std::rethrow_exception(failure);
  } catch (const std::bad_alloc&) {
    return tooLarge(s);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "the solve failed";
  }
}

struct SolverHandle {
  std::unique_ptr<duet::Retargeter> retargeter;
  duet::RetargetResult result;
  std::string report;
  std::atomic<int32_t> cancel{0};
  // asynchronous runs
  duet::RunControl control;
  std::vector<double> live;
  std::vector<int32_t> windowStates, windows, keyframes;
  std::thread thread;
  std::exception_ptr asyncFailure;
  int asyncStatus = 0;
};

// Runs the solve, then the measures and the report, into h (the synchronous and the
// asynchronous entry points share it). Returns 0 done, 1 cancelled.
int runInto(SolverHandle& h, const duet::Settings& st, duet::RunControl* control) {
  h.result = {};  // the last run's motion goes before this one's is made (a long take's peak memory)
  duet::Targets tg;
  h.result = h.retargeter->run(
      st, nullptr, [&h]() { return h.cancel.load(std::memory_order_relaxed) != 0; }, control, &tg);
  // a cancelled run in the background was replaced by a newer solve, which waits for this thread:
  // its measures (every frame, twice) would only delay that solve (an edit's, issue #14)
  if (control && h.result.cancelled) {
    h.report = "{\"cancelled\":true}";
    control->stage.store(duet::kStageCancelled);
    return duet::kRunCancelled;
  }
  h.report = duet::measuredReport(*h.retargeter, tg, st, h.result);
  if (control) control->stage.store(h.result.cancelled ? duet::kStageCancelled : duet::kStageDone);
  return h.result.cancelled ? duet::kRunCancelled : duet::kRunDone;
}

SolverHandle* get(void* h) { return static_cast<SolverHandle*>(h); }

}  // namespace

extern "C" {

const char* duet_last_error(void) { return lastError.c_str(); }

void* duet_solver_create(const uint8_t* scene, int length, int threads) {
  try {
    if (!scene || length <= 0) throw std::invalid_argument("no scene data");
    auto h = std::make_unique<SolverHandle>();
    duet::SceneInput s = duet::decodeScene(scene, size_t(length));
#ifdef __EMSCRIPTEN__
    // The module's memory is fixed: refuse clearly, before preprocessing, what cannot fit. Per
    // frame: about 10 copies of the positions (scene, the input buffer while it is decoded, naive
    // retarget and plant targets, preview, live, result), counted as 12, and the mesh, 4 bytes an
    // edge (solver/frame_meshes.h; 6 edges a vertex on the CMU takes, counted as 8): the 10-minute
    // take's heap top is about 430 MiB, 128 of them the cache below; beside them, bounded by the tasks in
    // flight and not by the take, the cache of factorised systems (SystemCache) and one Lv0 chunk or
    // Lv1 window per pthread of the pool (one per logical core, solver/lv0_chunks.h: dense blocks of
    // up to 60 keyframes).
    const size_t perFrame = size_t(s.vertices) * 3 * 8 * 12 + size_t(s.vertices + 9) * 8 * 4;
    const size_t cores = size_t(std::clamp(emscripten_num_logical_cores(), 1, 16));
    const size_t inFlight = (size_t(128) << 20) + cores * 60 * 3 * size_t(s.vertices) * s.vertices * 8 * 2;
    const size_t heap = emscripten_get_heap_size();
    if (size_t(s.frames) * perFrame + inFlight > heap / 10 * 8) throw std::bad_alloc();
#endif
#ifdef __EMSCRIPTEN__
    const int logicalCores = emscripten_num_logical_cores();
#else
    const int logicalCores = int(std::thread::hardware_concurrency());
#endif
    const int workers = std::clamp(threads, 1, std::clamp(logicalCores, 1, 16));
    h->retargeter = std::make_unique<duet::Retargeter>(std::move(s), true, nullptr, workers);
    return h.release();
  } catch (const std::bad_alloc&) {
    int32_t frames = 0, vertices = 0;  // from the buffer's header (api/solver_codec.h)
    if (scene && length >= 16) {
      std::memcpy(&frames, scene + 8, 4);
      std::memcpy(&vertices, scene + 12, 4);
    }
    lastError = tooLarge(frames, vertices);
    return nullptr;
  } catch (const std::exception& e) {
    lastError = e.what();
    return nullptr;
  }
}

void duet_solver_destroy(void* handle) {
  if (!handle) return;
  SolverHandle* h = get(handle);
  if (h->thread.joinable()) {
    h->cancel.store(1);
    h->thread.join();
  }
  delete h;
}

int duet_solver_frames(void* h) { return h ? get(h)->retargeter->scene().frames : 0; }
int duet_solver_vertices(void* h) { return h ? get(h)->retargeter->scene().vertices : 0; }
double duet_solver_preprocess_ms(void* h) { return h ? get(h)->retargeter->preprocessed().milliseconds : 0; }

int duet_solver_run(void* handle, const char* settingsText) {
  if (!handle || !settingsText) {
    lastError = "no solver or no settings";
    return -1;
  }
  SolverHandle& h = *get(handle);
  try {
    if (h.thread.joinable()) throw std::runtime_error("a run is still going on: finish it first");
    const duet::Settings st = duet::parseSettings(settingsText, h.retargeter->scene());
    h.cancel.store(0);
    return runInto(h, st, nullptr);
  } catch (const std::bad_alloc&) {
    lastError = tooLarge(h.retargeter->scene());
    return -1;
  } catch (const std::exception& e) {
    lastError = e.what();
    return -1;
  }
}

const double* duet_solver_positions(void* h) { return h ? get(h)->result.positions.data() : nullptr; }
const double* duet_solver_preview(void* h) {
  return h && !get(h)->result.preview.empty() ? get(h)->result.preview.data() : nullptr;
}
const char* duet_solver_report(void* h) { return h ? get(h)->report.c_str() : ""; }
int32_t* duet_solver_cancel_flag(void* h) { return h ? reinterpret_cast<int32_t*>(&get(h)->cancel) : nullptr; }

double duet_solver_keyframe_error(void* handle, int method, int count) {
  if (!handle || count < 2 || (method != duet::kKeyframesFd && method != duet::kKeyframesCs)) return -1;
  const duet::SceneInput& s = get(handle)->retargeter->scene();
  const auto keys = method == duet::kKeyframesFd
                        ? duet::frameDecimation(s.positions.data(), s.frames, s.vertices, count, s.frames)
                        : duet::curveSimplification(s.positions.data(), s.frames, s.vertices, count, s.frames);
  return duet::reconstructionError(s.positions.data(), s.frames, s.vertices, keys);
}

int duet_solver_mesh_edges(void* handle, int frame, int* edges_out, int max_edges) {
  if (!handle || !edges_out) return -1;
  const duet::Retargeter& r = *get(handle)->retargeter;
  if (frame < 0 || frame >= r.preprocessed().frames) return -1;
  const duet::LaplacianOperator L = duet::frameLaplacian(r.scene(), r.preprocessed(), frame);
  int n = 0;
  for (int j = 0; j < L.n; j++)
    for (int e = L.start[j]; e < L.start[j + 1]; e++)
      if (L.neighbour[e] > j) n++;
  if (n > max_edges) return -n;
  int k = 0;
  for (int j = 0; j < L.n; j++)
    for (int e = L.start[j]; e < L.start[j + 1]; e++)
      if (L.neighbour[e] > j) {
        edges_out[2 * k] = j;
        edges_out[2 * k + 1] = L.neighbour[e];
        k++;
      }
  return n;
}

int duet_solver_start(void* handle, const char* settingsText) {
  if (!handle || !settingsText) {
    lastError = "no solver or no settings";
    return -1;
  }
  SolverHandle& h = *get(handle);
  try {
    if (h.thread.joinable()) throw std::runtime_error("a run is still going on: finish it first");
    duet::Settings st = duet::parseSettings(settingsText, h.retargeter->scene());
    duet::validateSettings(h.retargeter->scene(), st);  // now, not on the thread
    const duet::SceneInput& s = h.retargeter->scene();
    // Once per scene, not per run: the reader reads a window's frames only once its state says
    // they are written (previewed, solved), so a frame not yet written may hold the last run's.
    if (h.live.size() != s.positions.size()) h.live.assign(s.positions.begin(), s.positions.end());
    const auto keys = st.method == duet::Method::MR ? h.retargeter->keyframes(st) : std::vector<int>{};
    const auto w = duet::lv1Windows(keys);
    h.keyframes.assign(keys.begin(), keys.end());
    h.windows.clear();
    for (auto [a, b] : w) {
      h.windows.push_back(a);
      h.windows.push_back(b);
    }
    h.windowStates.assign(std::max<size_t>(1, w.size()), 0);
    h.control.live = h.live.data();
    h.control.windowState = h.windowStates.data();
    h.control.windowCapacity = int(w.size());
    h.control.stage.store(duet::kStageKeyframes);
    h.control.callerEndsStage = true;  // runInto: done once the report is made
    h.control.playhead.store(st.playhead);
    h.cancel.store(0);
    h.asyncFailure = nullptr;
    h.thread = std::thread([&h, st]() {
      try {
        h.asyncStatus = runInto(h, st, &h.control);
      } catch (...) {
        h.asyncFailure = std::current_exception();
        h.asyncStatus = -1;
        h.control.stage.store(duet::kStageError);
      }
    });
    return 0;
  } catch (const std::exception& e) {
    lastError = e.what();
    return -1;
  }
}

int32_t* duet_solver_stage(void* h) { return h ? reinterpret_cast<int32_t*>(&get(h)->control.stage) : nullptr; }
int32_t* duet_solver_playhead(void* h) { return h ? reinterpret_cast<int32_t*>(&get(h)->control.playhead) : nullptr; }
double* duet_solver_live(void* h) { return h && !get(h)->live.empty() ? get(h)->live.data() : nullptr; }
int32_t* duet_solver_window_states(void* h) { return h ? get(h)->windowStates.data() : nullptr; }
int32_t* duet_solver_windows(void* h) { return h ? get(h)->windows.data() : nullptr; }
int duet_solver_window_count(void* h) { return h ? int(get(h)->windows.size() / 2) : 0; }
int32_t* duet_solver_keyframes(void* h) { return h ? get(h)->keyframes.data() : nullptr; }
int duet_solver_keyframe_count(void* h) { return h ? int(get(h)->keyframes.size()) : 0; }

int duet_solver_finish(void* handle) {
  if (!handle) return -1;
  SolverHandle& h = *get(handle);
  if (!h.thread.joinable()) {
    lastError = "no run to finish";
    return -1;
  }
  h.thread.join();
  if (h.asyncStatus < 0) lastError = failureMessage(h.asyncFailure, h.retargeter->scene());
  return h.asyncStatus;
}

}  // extern "C"
