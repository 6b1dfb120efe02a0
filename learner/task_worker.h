#pragma once
// A second thread for the update's coarse tasks (CopoTrainer: the value nets beside the policy,
// the LCF step's two policy gradients side by side). One persistent thread that sleeps on a
// condition variable between tasks, so an idle worker costs nothing and a loaded machine never
// sees it spin; its matrix products run on that one thread (no OpenMP team of its own).
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace copo::learner {

class TaskWorker {
 public:
  TaskWorker();
  ~TaskWorker();
  TaskWorker(const TaskWorker&) = delete;
  TaskWorker& operator=(const TaskWorker&) = delete;

  // Starts `task` on the worker; one task at a time (wait() before the next).
  void run(std::function<void()> task);
  // Blocks until the task has finished; rethrows what it threw.
  void wait();

 private:
  void loop();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> task_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace copo::learner
