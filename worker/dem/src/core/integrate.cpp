// Per-particle gather in a fixed order (own pairs, pairs as second piece, wall candidates),
// gravity, PFC local damping per degree of freedom, and the leapfrog update (PHYSICS.md 6):
//   F_d,k = -alpha |F_k| sign(v_k^{n-1/2}),  v^{n+1/2} = v^{n-1/2} + dt (F + F_d)/m,
//   x^{n+1} = x^n + dt v^{n+1/2}  (likewise for the spin with I = 0.4 m R^2).
// With sleeping soil (ModelParams::sleep) a sleeping ball is skipped (it wakes here when the
// contact passes stirred it) and an awake one falls asleep after sleep_steps_ quiet steps.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "core/state.h"

namespace furrow::dem::detail {
namespace {

// Branch-free (a vibrating ball's velocity flips sign at random: a branch here mispredicted
// often enough to cost a tenth of a bonded run); exactly +1, -1 or 0 as before.
inline double sgn(double v) {
  return static_cast<double>(v > 0) - static_cast<double>(v < 0);
}

}  // namespace

void Impl::wake_all() {
  std::fill(p.asleep.begin(), p.asleep.end(), 0);
  std::fill(p.deep.begin(), p.deep.end(), 0);
  std::fill(p.quiet.begin(), p.quiet.end(), 0);
  std::fill(p.fsum.begin(), p.fsum.end(), 0.0);
  std::fill(p.moving.begin(), p.moving.end(), 1);
}

void Impl::update_deep_sleep(const std::vector<std::uint32_t>& changed) {
  const std::size_t n = p.size();
  const std::uint8_t* asleep = p.asleep.data();
  const bool wake_on_force = wake_force_fraction_ > 0;
  const std::uint32_t* first = pairs.first.data();
  const std::uint32_t* pj = pairs.j.data();
  const std::uint32_t* pi = pairs.i.data();
  const std::uint32_t* sstart = pairs.second_start.data();
  const std::uint32_t* spair = pairs.second_pair.data();
  auto deep_of = [&](std::size_t i) -> std::uint8_t {
    if (!asleep[i] || (wake_on_force && std::isnan(p.fsum[3 * i]))) return 0;
    for (std::uint32_t q = first[i]; q < first[i + 1]; ++q)
      if (!asleep[pj[q]]) return 0;
    for (std::uint32_t k = sstart[i]; k < sstart[i + 1]; ++k)
      if (!asleep[pi[spair[k]]]) return 0;
    return 1;
  };
  if (deep_all_stale_) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) p.deep[i] = deep_of(i);
    deep_all_stale_ = false;
    return;
  }
  if (changed.empty()) return;
  // the changed balls and their partners, each once
  deep_mark_.resize(n, 0);
  std::vector<std::uint32_t> todo;
  auto mark = [&](std::uint32_t k) {
    if (!deep_mark_[k]) deep_mark_[k] = 1, todo.push_back(k);
  };
  for (std::uint32_t i : changed) {
    mark(i);
    for (std::uint32_t q = first[i]; q < first[i + 1]; ++q) mark(pj[q]);
    for (std::uint32_t k = sstart[i]; k < sstart[i + 1]; ++k) mark(pi[spair[k]]);
  }
  for (std::uint32_t k : todo) {
    p.deep[k] = deep_of(k);
    deep_mark_[k] = 0;
  }
}

void Impl::split_work() {
  const std::size_t n = p.size();
  const int nt = omp_get_max_threads();
  split_.assign(nt + 1, n);
  split_[0] = 0;
  if (!sleep_on_ || nt == 1 || n == 0) {
    for (int t = 1; t < nt; ++t) split_[t] = n * t / nt;
    return;
  }
  // work of a ball: its Verlet pairs (owned and as second piece), or one unit deep asleep
  const std::uint32_t* first = pairs.first.data();
  const std::uint32_t* sstart = pairs.second_start.data();
  auto work = [&](std::size_t i) -> std::uint64_t {
    return p.deep[i] ? 1 : 1 + (first[i + 1] - first[i]) + (sstart[i + 1] - sstart[i]);
  };
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < n; ++i) total += work(i);
  std::uint64_t sum = 0;
  int t = 1;
  for (std::size_t i = 0; i < n && t < nt; ++i) {
    sum += work(i);
    while (t < nt && sum * nt >= total * static_cast<std::uint64_t>(t)) split_[t++] = i + 1;
  }
}

std::pair<std::int64_t, std::int64_t> Impl::thread_range(int t, int nt) const {
  if (split_.size() == static_cast<std::size_t>(nt) + 1)
    return {static_cast<std::int64_t>(split_[t]), static_cast<std::int64_t>(split_[t + 1])};
  const auto n = static_cast<std::int64_t>(p.size());
  return {n * t / nt, n * (t + 1) / nt};
}

void Impl::derive_sleep_thresholds() {
  double r_min = 0, m_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    r_min = i == 0 ? p.radius[i] : std::min(r_min, p.radius[i]);
    m_max = std::max(m_max, p.mass[i]);
  }
  if (!(r_min > 0)) return;
  const SleepParams& sp = params.sleep;
  // the softest ball-ball contact (kn = A E*/L = pi r E*/2) under the heaviest ball
  const double kn = std::numbers::pi * r_min * params.ball_ball.effective_modulus_pa / 2;
  sleep_speed_ = sp.speed_m_s > 0 ? sp.speed_m_s : norm(params.gravity) * std::sqrt(m_max / kn);
  // two periods of that contact: a window over which a vibration's force averages out, and
  // long enough to see the slow collective mode of a settling column (one period was not: a
  // 6-high stack then slept in it with 15 % of its weight missing from the floor)
  const double t_q = sp.quiet_time_s > 0 ? sp.quiet_time_s
                                         : 4 * std::numbers::pi * std::sqrt(m_max / kn);
  sleep_steps_ = static_cast<std::uint32_t>(std::max(1.0, std::ceil(t_q / dt)));
  // the stiffest ball-ball spring over the softest contact: the bond of two equal balls has
  // kn-bar A-bar / kn = lambda-bar^2 E-bar* / E*
  const double lambda = params.bond.radius_multiplier;
  const double ratio = params.bond.effective_modulus_pa > 0
                           ? lambda * lambda * params.bond.effective_modulus_pa /
                                 params.ball_ball.effective_modulus_pa
                           : 1.0;
  wake_force_fraction_ = !sp.wake_on_force             ? 0.0
                         : sp.wake_force_fraction > 0 ? sp.wake_force_fraction
                                                      : std::sqrt(std::max(1.0, ratio));
}

void Impl::integrate() {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const double alpha = params.local_damping;
  const Vec3 g = params.gravity;
  const double h = dt;
  const bool energy_on = params.track_energy;
  const Pairs& C = pairs;
  double* x = p.pos.data();
  double* v = p.vel.data();
  double* w = p.spin.data();
  const double* ref = p.ref_pos.data();
  double max_d2 = 0;
  std::vector<double>& damp_work = damping_work_;
  if (energy_on) damp_work.resize(n);
  const double* acc = C.acc.data();
  const double* slot = C.slots.values.data();
  const std::uint32_t* sslot = C.second_slot.data();
  const std::uint32_t* sstart = C.second_start.data();
  const std::uint32_t* wfirst = wc.first.data();
  const double* wf = wc.f.data();
  const double* wt = wc.t.data();
  const double* mass = p.mass.data();
  const double* inv_mass = p.inv_mass.data();
  const double* inv_inertia = p.inv_inertia.data();
  const double* applied = p.any_applied ? p.applied.data() : nullptr;
  double* dwork = energy_on ? damp_work.data() : nullptr;
  const bool sleep = sleep_on_;
  std::uint8_t* asleep = p.asleep.data();
  std::uint8_t* moving = p.moving.data();
  std::uint8_t* stir = p.stir.data();
  std::uint32_t* quiet = p.quiet.data();
  double* fsum = p.fsum.data();
  const double vs2 = sleep_speed_ * sleep_speed_;
  const double fs = params.sleep.force_fraction * norm(g), fs2 = fs * fs;  // per kg
  const std::uint32_t quiet_steps = sleep_steps_;
  const double* rad = p.radius.data();
  const double* frozen = p.frozen.data();
  const double wake_f = wake_force_fraction_ * norm(g);  // per kg
  const bool wake_on_force = sleep && wake_f > 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t n_asleep = 0;
  // The unbalanced force and torque on ball i in the fixed order: its own pairs, the pairs where
  // it is the second piece, its wall contacts, gravity, the applied force.
  auto gather = [&](std::int64_t i, Vec3& f, Vec3& t) {
    const double* a = &acc[6 * i];
    double f0 = a[0], f1 = a[1], f2 = a[2], t0 = a[3], t1 = a[4], t2 = a[5];
    for (std::uint32_t k = sstart[i]; k < sstart[i + 1]; ++k) {
      // laid out in this order at the rebuild; the zero place for a pair that does not touch:
      // the same additions as a zero slot
      const double* o = &slot[kPlaceSize * std::size_t{sslot[k]}];
      f0 += o[0];
      f1 += o[1];
      f2 += o[2];
      t0 += o[3];
      t1 += o[4];
      t2 += o[5];
    }
    f = {f0, f1, f2};
    t = {t0, t1, t2};
    for (std::uint32_t c = wfirst[i]; c < wfirst[i + 1]; ++c) {
      f += Vec3{wf[3 * c], wf[3 * c + 1], wf[3 * c + 2]};
      t += Vec3{wt[3 * c], wt[3 * c + 1], wt[3 * c + 2]};
    }
    f += g * mass[i];
    if (applied) f += Vec3{applied[3 * i], applied[3 * i + 1], applied[3 * i + 2]};
  };
  std::uint8_t* deep = p.deep.data();
  // the balls whose sleeping state changed this step, per thread (update_deep_sleep)
  std::vector<std::vector<std::uint32_t>> changed(sleep ? omp_get_max_threads() : 0);
#pragma omp parallel reduction(max : max_d2) reduction(+ : n_asleep)
  {
  const auto [i0, i1] = thread_range(omp_get_thread_num(), omp_get_num_threads());
  for (std::int64_t i = i0; i < i1; ++i) {
    if (sleep && deep[i] && !stir[i]) {
      // deep asleep: its force is what it was (update_deep_sleep), so it stays asleep
      ++n_asleep;
      if (dwork) dwork[i] = 0;
      const double d0 = x[3 * i] - ref[3 * i], d1 = x[3 * i + 1] - ref[3 * i + 1],
                   d2c = x[3 * i + 2] - ref[3 * i + 2];
      max_d2 = std::max(max_d2, d0 * d0 + d1 * d1 + d2c * d2c);
      continue;
    }
    if (sleep && asleep[i]) {
      // not integrated: it stays where it fell asleep, at rest, until a moving contact partner
      // or a moving wall stirs it, or (force wake rule) its force moves away from what it was
      // when it fell asleep; it is integrated from the next step on
      bool wake = stir[i] != 0;
      if (wake_on_force && !wake) {
        // its whole force: the pairs with sleeping partners it owns are skipped by the contact
        // pass, which leaves their (unchanged) force in `frozen`
        Vec3 f, t;
        gather(i, f, t);
        f += Vec3{frozen[3 * i], frozen[3 * i + 1], frozen[3 * i + 2]};
        double* fr = &fsum[3 * i];
        if (std::isnan(fr[0])) {  // the first step asleep: the force where it sleeps
          fr[0] = f.x;
          fr[1] = f.y;
          fr[2] = f.z;
          changed[omp_get_thread_num()].push_back(static_cast<std::uint32_t>(i));
        } else {
          const Vec3 d = f - Vec3{fr[0], fr[1], fr[2]};
          wake = dot(d, d) > wake_f * wake_f * mass[i] * mass[i];
        }
      }
      if (wake) {
        asleep[i] = 0;
        deep[i] = 0;
        changed[omp_get_thread_num()].push_back(static_cast<std::uint32_t>(i));
        quiet[i] = 0;
        fsum[3 * i] = fsum[3 * i + 1] = fsum[3 * i + 2] = 0;
      } else {
        ++n_asleep;
      }
      stir[i] = 0;
      if (dwork) dwork[i] = 0;
      const double d0 = x[3 * i] - ref[3 * i], d1 = x[3 * i + 1] - ref[3 * i + 1],
                   d2c = x[3 * i + 2] - ref[3 * i + 2];
      max_d2 = std::max(max_d2, d0 * d0 + d1 * d1 + d2c * d2c);
      continue;
    }
    Vec3 f, t;
    gather(i, f, t);
    const double m = mass[i];
    const Vec3 v0{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    const Vec3 w0{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    Vec3 fd{}, td{};
    if (alpha > 0) {
      fd = {-alpha * std::abs(f.x) * sgn(v0.x), -alpha * std::abs(f.y) * sgn(v0.y),
            -alpha * std::abs(f.z) * sgn(v0.z)};
      td = {-alpha * std::abs(t.x) * sgn(w0.x), -alpha * std::abs(t.y) * sgn(w0.y),
            -alpha * std::abs(t.z) * sgn(w0.z)};
    }
    const Vec3 v1 = v0 + (f + fd) * (h * inv_mass[i]);
    const Vec3 w1 = w0 + (t + td) * (h * inv_inertia[i]);
    if (dwork) {
      // work of the damping force over the step with the mid-step velocity
      dwork[i] = -(dot(fd, v0 + v1) + dot(td, w0 + w1)) * 0.5 * h;
    }
    v[3 * i] = v1.x;
    v[3 * i + 1] = v1.y;
    v[3 * i + 2] = v1.z;
    w[3 * i] = w1.x;
    w[3 * i + 1] = w1.y;
    w[3 * i + 2] = w1.z;
    if (sleep) {
      const double r = rad[i];
      // f: the unbalanced force (contacts, gravity, applied; before local damping).
      // moving: faster than the threshold (it stirs its partners); quiet: not moving and not
      // stirred. The unbalanced force is summed over the quiet window: a ball vibrating on its
      // stiff bonds has large forces of either sign at a small speed, a ball creeping in a slow
      // collective mode a small speed and a force of one sign; only the second must not sleep.
      const bool mv = dot(v1, v1) > vs2 || dot(w1, w1) * r * r > vs2;
      moving[i] = mv ? 1 : 0;
      double* fw = &fsum[3 * i];
      if (mv || stir[i]) {
        quiet[i] = 0;
        fw[0] = fw[1] = fw[2] = 0;
      } else {
        ++quiet[i];
        fw[0] += f.x;
        fw[1] += f.y;
        fw[2] += f.z;
      }
      stir[i] = 0;
      if (quiet[i] >= quiet_steps) {
        const double q = quiet[i];
        if (fw[0] * fw[0] + fw[1] * fw[1] + fw[2] * fw[2] <= fs2 * m * m * q * q) {
          asleep[i] = 1;  // falls asleep at rest
          changed[omp_get_thread_num()].push_back(static_cast<std::uint32_t>(i));
          moving[i] = 0;
          for (int k = 0; k < 3; ++k) v[3 * i + k] = w[3 * i + k] = 0;
          ++n_asleep;
        }
        quiet[i] = 0;  // a new window either way
        fw[0] = fw[1] = fw[2] = 0;
        // the force wake rule's reference is taken at the next step, where the ball sleeps
        if (wake_on_force && asleep[i]) fw[0] = nan;
      }
    }
    const double x0 = x[3 * i] + h * v1.x, x1 = x[3 * i + 1] + h * v1.y,
                 x2 = x[3 * i + 2] + h * v1.z;
    x[3 * i] = x0;
    x[3 * i + 1] = x1;
    x[3 * i + 2] = x2;
    const double d0 = x0 - ref[3 * i], d1 = x1 - ref[3 * i + 1], d2c = x2 - ref[3 * i + 2];
    const double d2 = d0 * d0 + d1 * d1 + d2c * d2c;
    if (d2 > max_d2) max_d2 = d2;
  }
  }
  if (energy_on) {
    double s = 0;
    for (std::int64_t i = 0; i < n; ++i) s += damp_work[i];
    energy.dissipated_local_damping += s;
  }
  if (sleep) {
    std::vector<std::uint32_t> all;
    for (const auto& c : changed) all.insert(all.end(), c.begin(), c.end());
    update_deep_sleep(all);
  }
  max_disp_ = std::sqrt(max_d2);
  stats.asleep = static_cast<std::size_t>(n_asleep);
  stats.asleep_ball_steps += n_asleep;
}

}  // namespace furrow::dem::detail
