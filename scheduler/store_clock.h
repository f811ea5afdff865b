#pragma once
// The store's time seam: seconds since the Unix epoch, as a double, from a
// Clock, so that tests move time by hand (lease expiry without sleeping).

namespace rheo {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;  // seconds since the Unix epoch
};

class SystemClock : public Clock {
 public:
  double now() const override;
};

// A clock that only moves when told to (tests).
class ManualClock : public Clock {
 public:
  explicit ManualClock(double t = 1.0e9) : t_(t) {}
  double now() const override { return t_; }
  void set(double t) { t_ = t; }
  void advance(double dt) { t_ += dt; }

 private:
  double t_;
};

}  // namespace rheo
