#pragma once
// A watchdog for one event-loop turn of GL work: arm(ms, fn) runs `fn` on a thread of its own
// once `ms` have passed, unless disarm() came first. The volume view arms it around a progressive
// full-data step with a call of FullDataPipeline::requestCancel (thread-safe; the pipeline stops
// between waves with a consistent cache and the next step resumes), so one step never holds the
// GUI thread much longer than the deadline however large a batch is.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace mvr::ui {

class StepDeadline {
public:
    StepDeadline();
    ~StepDeadline();
    StepDeadline(const StepDeadline&) = delete;
    StepDeadline& operator=(const StepDeadline&) = delete;

    void arm(double ms, std::function<void()> fn);
    // Returns whether the deadline had passed (fn ran) before it was disarmed.
    bool disarm();

private:
    void loop();
    std::mutex mutex_;
    std::condition_variable cv_;
    std::function<void()> fn_;
    std::chrono::steady_clock::time_point due_;
    bool armed_ = false, fired_ = false, quit_ = false;
    std::thread thread_;
};

} // namespace mvr::ui
