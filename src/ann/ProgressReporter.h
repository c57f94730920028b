#pragma once
// Progress of long index operations. `fraction` runs from 0 to 1 within each named stage
// ("dedup", "hash", "train", "add", "load", "save", …); a stage always ends with fraction 1.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

namespace mvr::ann {

using ProgressFn = std::function<void(double fraction, const std::string& stage)>;

// A ProgressFn may throw this to abort the operation it reports on (a closing window's index
// build): builds stop at their next report, IndexCache passes it on (it is no reason to rebuild),
// and nothing is cached. Other exceptions from a ProgressFn are errors of the operation.
struct Cancelled : std::runtime_error {
    Cancelled() : std::runtime_error("cancelled") {}
};

// Throttles per-item updates to one callback per 1 % (callbacks may reach a UI thread queue; one
// per item would flood it), and never calls an empty ProgressFn.
class ProgressReporter {
public:
    ProgressReporter(const ProgressFn& fn, std::string stage, std::int64_t total)
        : fn_(fn), stage_(std::move(stage)), total_(total > 0 ? total : 1) {
        if (fn_) fn_(0.0, stage_);
    }
    // `done` items of `total`; reports when another whole percent has been reached.
    void update(std::int64_t done) {
        if (!fn_) return;
        const std::int64_t percent = done * 100 / total_;
        if (percent > lastPercent_ && percent < 100) {
            lastPercent_ = percent;
            fn_(double(done) / double(total_), stage_);
        }
    }
    void finish() {
        if (fn_ && !finished_) fn_(1.0, stage_);
        finished_ = true;
    }

private:
    ProgressFn fn_;
    std::string stage_;
    std::int64_t total_;
    std::int64_t lastPercent_ = 0;
    bool finished_ = false;
};

} // namespace mvr::ann
