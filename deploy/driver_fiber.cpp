#include "deploy/driver_fiber.hpp"

#include <memory>
#include <stdexcept>
#include <utility>

#include <boost/context/protected_fixedsize_stack.hpp>

namespace tdswitch::deploy {

namespace {
// As much as a thread's default stack: the driver writes files, checkpoints and JSON from it. The
// pages are touched only as used; a guard page below turns an overflow into a fault.
constexpr std::size_t kStackBytes = 8u << 20;
}  // namespace

DriverFiber::DriverFiber(std::function<void()> body) : body_(std::move(body)) {
  fiber_ = boost::context::fiber(std::allocator_arg, boost::context::protected_fixedsize_stack(kStackBytes),
                                 [this](boost::context::fiber&& caller) {
                                   caller_ = std::move(caller);
                                   try {
                                     body_();
                                   } catch (const boost::context::detail::forced_unwind&) {
                                     throw;  // a fiber destroyed before its end unwinds this way
                                   } catch (...) {
                                     error_ = std::current_exception();
                                   }
                                   request_ = Request::kDone;
                                   return std::move(caller_);
                                 });
}

DriverFiber::Request DriverFiber::resume() {
  if (!fiber_) throw std::logic_error("DriverFiber::resume: the fiber has ended or is running");
  fiber_ = std::move(fiber_).resume();
  return request_;
}

void DriverFiber::suspend(Request why) {
  request_ = why;
  caller_ = std::move(caller_).resume();
}

}  // namespace tdswitch::deploy
