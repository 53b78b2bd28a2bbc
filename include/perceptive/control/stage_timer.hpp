#pragma once
/// \file
/// Hook through which a controller reports the durations of its own sub-stages (contact schedule,
/// footholds, ZMP hand-off, swing, WBC, impedance, ...) without reading a clock itself: the library
/// reads no clocks, the runner (the app) owns the clock and implements StageTimer.
#include <string>

namespace perceptive {

/// Implemented by the runner. Stages are registered at setup time; begin()/end() are real-time safe.
class StageTimer {
 public:
  virtual ~StageTimer() = default;
  /// Registers a stage called `name` and returns its id (setup time only; may allocate).
  /// \throws std::length_error when the timer's fixed capacity is exhausted.
  virtual int addStage(const std::string& name) = 0;
  /// Marks the start of stage `id` in the current tick. Unknown ids are ignored. Never allocates.
  virtual void begin(int id) noexcept = 0;
  /// Marks the end of stage `id` and records its duration since the matching begin(). Never allocates.
  virtual void end(int id) noexcept = 0;
};

/// Optional second interface of a Controller that reports sub-stages; the runner finds it with
/// dynamic_cast and calls attachStageTimer() once at setup, before the first update().
class StageTimedController {
 public:
  virtual ~StageTimedController() = default;
  /// Registers the controller's stages with `timer` and keeps the reference for update(). The timer
  /// must outlive the controller's use of it. May allocate (setup time).
  virtual void attachStageTimer(StageTimer& timer) = 0;
};

/// RAII helper: begin(id) on construction, end(id) on destruction; a null timer does nothing.
class ScopedStage {
 public:
  ScopedStage(StageTimer* timer, int id) noexcept : timer_(timer), id_(id) {
    if (timer_ != nullptr) timer_->begin(id_);
  }
  ~ScopedStage() {
    if (timer_ != nullptr) timer_->end(id_);
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  StageTimer* timer_;
  int id_;
};

}  // namespace perceptive
