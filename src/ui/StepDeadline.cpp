#include "ui/StepDeadline.h"

namespace mvr::ui {

StepDeadline::StepDeadline() : thread_([this] { loop(); }) {}

StepDeadline::~StepDeadline() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
}

void StepDeadline::arm(double ms, std::function<void()> fn) {
    {
        std::lock_guard lock(mutex_);
        fn_ = std::move(fn);
        due_ = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long long>(ms * 1000.0));
        armed_ = true;
        fired_ = false;
    }
    cv_.notify_all();
}

bool StepDeadline::disarm() {
    std::lock_guard lock(mutex_); // fn runs under the lock: after this, it is not running
    armed_ = false;
    fn_ = nullptr;
    return fired_;
}

void StepDeadline::loop() {
    std::unique_lock lock(mutex_);
    while (!quit_) {
        if (!armed_) {
            cv_.wait(lock);
            continue;
        }
        if (cv_.wait_until(lock, due_) == std::cv_status::timeout && armed_ && std::chrono::steady_clock::now() >= due_) {
            armed_ = false;
            fired_ = true;
            if (fn_) fn_();
        }
    }
}

} // namespace mvr::ui
