#include "learner/task_worker.h"

#include <stdexcept>
#include <utility>

#include "common/nn/dnnl_gemm.h"

namespace copo::learner {

TaskWorker::TaskWorker() : thread_([this] { loop(); }) {}

TaskWorker::~TaskWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void TaskWorker::run(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) throw std::logic_error("TaskWorker::run while a task is running");
    task_ = std::move(task);
    busy_ = true;
    error_ = nullptr;
  }
  wake_.notify_one();
}

void TaskWorker::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !busy_; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void TaskWorker::loop() {
  // This thread's products: one thread each (the main thread runs the other task meanwhile).
  nn::set_matmul_threads(1);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return busy_ || stop_; });
    if (stop_) return;
    std::function<void()> task = std::move(task_);
    lock.unlock();
    std::exception_ptr error;
    try {
      task();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    busy_ = false;
    done_.notify_all();
  }
}

}  // namespace copo::learner
