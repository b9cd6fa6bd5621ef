// rectsample-render: the progress bar on stderr (--progress): drawn from a thread of its own
// every 200 ms once the render has run for a second, erased when it ends.
#pragma once

#include "tick_clock.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

namespace rsr {

class progress_bar {
public:
    /// Shows `done` of `total` units since `start`; draws nothing when `on` is false.
    progress_bar(bool on, int total, const std::atomic<int>& done, clock_type::time_point start) {
        if (!on) return;
        bar_ = std::thread([this, total, &done, start]() {
            bool shown = false;
            std::unique_lock<std::mutex> lock(mu_);
            while (!finished_.load()) {
                cv_.wait_for(lock, std::chrono::milliseconds(200));
                const double el = std::chrono::duration<double>(clock_type::now() - start).count();
                if (finished_.load() || el < 1.0) continue;
                const int d = done.load();
                const int width = 40, fill = d * width / total;
                std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %.1f s", fill, "========================================",
                             width - fill, "", d * 100 / total, el);
                std::fflush(stderr);
                shown = true;
            }
            if (shown) std::fprintf(stderr, "\r%*s\r", 60, "");
        });
    }
    ~progress_bar() { finish(); }
    progress_bar(const progress_bar&) = delete;
    progress_bar& operator=(const progress_bar&) = delete;

    /// Stop drawing and erase the bar.
    void finish() {
        finished_.store(true);
        if (bar_.joinable()) {
            cv_.notify_all();
            bar_.join();
        }
    }

private:
    std::atomic<bool> finished_{false};
    std::mutex mu_;
    std::condition_variable cv_;
    std::thread bar_;
};

}  // namespace rsr
