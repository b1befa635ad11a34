#pragma once
// The engine's storage (private). Per-particle quantities are separate arrays, one per
// quantity (xyz triples packed, as LAMMPS x[i][3]): a neighbour j costs one cache line per
// quantity. Per-contact history and per-contact force slots are arrays indexed by pair.
#include <bit>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "furrow/dem/params.h"
#include "furrow/dem/simulation.h"
#include "furrow/dem/vec3.h"
#include "furrow/dem/wall.h"

namespace furrow::dem::detail {

inline Vec3 load3(const std::vector<double>& a, std::size_t i) {
  return {a[3 * i], a[3 * i + 1], a[3 * i + 2]};
}
inline void store3(std::vector<double>& a, std::size_t i, const Vec3& v) {
  a[3 * i] = v.x;
  a[3 * i + 1] = v.y;
  a[3 * i + 2] = v.z;
}

struct Particles {
  std::vector<double> pos, vel, spin;  // 3 per particle
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<double> ref_pos;  // position at the last neighbour build (3 per particle)
  std::vector<double> applied;  // applied force (3 per particle), N
  bool any_applied = false;
  // Sleeping soil (ModelParams::sleep), sized with the particles at each rebuild: asleep; moving
  // (speed above the threshold after the last step); stir (this step: a moving contact partner
  // or a moving wall nearby; written by the contact passes, read and cleared in integrate);
  // quiet (consecutive quiet steps) and fsum (the unbalanced force summed over them, 3 each).
  std::vector<std::uint8_t> asleep, moving, stir;
  std::vector<std::uint32_t> quiet;
  // fsum: while awake the unbalanced force summed over the quiet window; while asleep (with the
  // force wake rule) the unbalanced force at the position it sleeps in (NaN until known).
  std::vector<double> fsum;
  // With the force wake rule: a sleeping ball's force from its own pairs (i < j) with sleeping
  // partners, this step (3 each; the contact pass writes it, integrate reads it).
  std::vector<double> frozen;
  // deep: asleep, every Verlet partner asleep too and (with the force wake rule) its reference
  // force known. Nothing in its force can change until a partner wakes or a moving wall stirs
  // it, so the contact pass skips its pairs and integrate its gather. A function of `asleep`
  // over the pair list, kept up to date from the balls whose state changed (update_deep_sleep).
  std::vector<std::uint8_t> deep;
  std::vector<std::uint32_t> id;     // stable id
  std::vector<std::uint32_t> index;  // id -> current index
  std::size_t size() const { return radius.size(); }
};

// A parallel bond (PHYSICS.md section 2). Lives in Impl::bonds for the whole run (its index
// is stable); a pair points at it. Vectors are in the world frame, rotated with the contact.
struct Bond {
  std::uint32_t id_a = 0, id_b = 0;  // stable particle ids, id_a < id_b
  std::uint8_t state = 3;            // 3 bonded, 1 broken in tension, 2 broken in shear
  double fn = 0;                     // normal force, tension positive (N)
  Vec3 fs, mt, mb;                   // shear force (N), twist and bending moment (N m)
  double kn_a = 0, ks_a = 0;         // kn-bar A-bar, ks-bar A-bar (N/m)
  double kn_i = 0, ks_j = 0;         // kn-bar I-bar (bending), ks-bar J-bar (twist) (N m/rad)
  double area = 0, radius = 0, inertia = 0, polar = 0;  // A-bar, R-bar, I-bar, J-bar
  double tensile_pa = 0, cohesion_pa = 0, tan_phi = 0, mcf = 1;
};

// True when two bonds' constants (everything but the ids, the state and the load) have the same
// bits, so that either can stand for the other in the law.
inline bool same_bond_consts(const Bond& a, const Bond& b) {
  const double ca[] = {a.kn_a, a.ks_a, a.kn_i, a.ks_j, a.area, a.radius,
                       a.inertia, a.polar, a.tensile_pa, a.cohesion_pa, a.tan_phi, a.mcf};
  const double cb[] = {b.kn_a, b.ks_a, b.kn_i, b.ks_j, b.area, b.radius,
                       b.inertia, b.polar, b.tensile_pa, b.cohesion_pa, b.tan_phi, b.mcf};
  for (int k = 0; k < 12; ++k)
    if (std::bit_cast<std::uint64_t>(ca[k]) != std::bit_cast<std::uint64_t>(cb[k])) return false;
  return true;
}

// Places of one kind of contact state (core/places.cpp): 6 doubles each; place 0 holds zeros and
// is never written, so a pair without a place reads zeros without a branch. Free places wait in
// one pool per thread of the contact pass (each thread takes from and gives back to its own) and,
// between passes, in `spare`.
inline constexpr std::uint32_t kNoPlace = 0;
inline constexpr int kPlaceSize = 6;
struct PlaceArray {
  std::vector<double> values;  // kPlaceSize per place
  std::vector<std::vector<std::uint32_t>> pools;
  std::vector<std::uint32_t> spare;
  double* at(std::uint32_t c) { return values.data() + kPlaceSize * std::size_t{c}; }
  const double* at(std::uint32_t c) const { return values.data() + kPlaceSize * std::size_t{c}; }
  std::size_t count() const { return values.size() / kPlaceSize; }
  void grow_spare(std::size_t more);   // `more` new spare places (the zero place made first)
  std::uint32_t take_serial();         // a spare place, zeroed (serial callers)
  // Before a pass of nt threads: every pool holds at least `reserve` places, none more than 4x.
  void fill_pools(int nt, std::size_t reserve);
};

// Ball-ball candidate pairs (Verlet list), sorted by (i, j) with i < j.
//
// The contact state is compact: of the ~4.4 Verlet pairs a particle has, ~2 touch, and only a
// pair that touches or is bonded holds a history place (its linear shear force, then the contact
// normal at the last step; zero = new contact) and a slot place (the force and the torque on j,
// written by the contact pass, read by the gather). A pair takes both from its thread's pools
// when it starts touching and gives them back when it stops; each rebuild lays the history
// places out again in pair order (moved in place) and the slots in the gather's order, so that
// the contact pass and the gather read them nearly in order. The others read place 0's zeros: the
// gather adds a zero slot for them as it did for an inactive pair before 25 December (the same
// additions, the same bits).
struct Pairs {
  std::vector<std::uint32_t> i, j;
  std::vector<std::uint32_t> first;  // first[i]..first[i+1]: pairs whose first particle is i
  std::vector<std::uint32_t> second_start, second_pair;  // CSR: pairs whose second is i
  std::vector<std::uint32_t> place;        // per pair: its history place (kNoPlace: none)
  std::vector<std::uint32_t> slot;         // per pair: its slot place (kNoPlace with `place`)
  std::vector<std::uint32_t> second_slot;  // per gather position: slot[second_pair[k]]
  PlaceArray history, slots;
  // per thread: the new contacts whose pools ran dry in a pass, and their 12 values each
  // (history, then slot), given places after the pass
  std::vector<std::vector<std::uint32_t>> overflow_pair;
  std::vector<std::vector<double>> overflow_values;
  std::vector<double> roll;          // rolling-resistance spring moment (3), only with rolling on
  std::vector<std::int32_t> bond;    // index into Impl::bonds or -1
  // 1 while the pair's bond is intact: bonds[bond].state == 3 mirrored per pair, so that the
  // contact pass tests it without reading the bond (a cache miss a pair). Set by the neighbour
  // build and install_bonds, cleared by the contact pass when the bond breaks.
  std::vector<std::uint8_t> bonded;
  std::vector<std::uint32_t> second_pos;  // per pair: its gather position
  std::vector<double> acc;  // per particle: sum over its own pairs (i, j > i) of force, torque
  std::vector<double> e_fric, e_dash;  // dissipated this step (J), only when tracking energy
  std::size_t size() const { return i.size(); }
  bool active(std::size_t q) const { return place[q] != kNoPlace; }
  const double* history_of(std::size_t q) const { return history.at(place[q]); }
  // Both places for pair q (touching or bonded from now on), zeroed; serial callers only
  // (install_bonds, the pass's overflow).
  void take_places_serial(std::size_t q);
  // Before a contact pass of nt threads: both kinds' pools filled (PlaceArray::fill_pools).
  void fill_pools(int nt);
};

constexpr int kWallSlots = 4;  // contact patches one particle can have with one wall

struct WallSlot {
  std::uint32_t patch = 0;
  bool used = false;
  Vec3 shear, normal, roll;
};

// Particle-wall candidates, sorted by particle then wall.
struct WallCandidates {
  std::vector<std::uint32_t> particle, wall;
  std::vector<std::uint32_t> first;  // per particle CSR into candidates
  std::vector<WallSlot> slots;       // kWallSlots per candidate
  std::vector<double> f, t, mw;      // force and torque on the ball; moment on wall about origin
  std::vector<double> e_fric, e_dash, e_work;
  std::vector<std::int32_t> ncontacts;
  std::size_t size() const { return particle.size(); }
};

struct WallState {
  std::unique_ptr<Wall> geometry;
  LinearContactParams material;
  WallMotion motion;
  double rot0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // R0 columns = body axes (row-major 3x3)
  Vec3 origin_base;                              // origin at time_base
  double time_base = 0;                          // when the motion was last set
  double angle = 0;      // accumulated spin angle since the motion was set (rad)
  double spin_rate = 0;  // current (rad/s)
  double rot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // Q R0, current
  Vec3 origin;                                  // current
  // at the last candidate build: to decide when to rebuild
  Vec3 origin_ref;
  double angle_ref = 0;
  double extent = 0;  // max distance of the body bounds from the body origin (m)
  WallLoad load;      // last step, moment about the origin
};

// Buffers the neighbour rebuild reuses from one rebuild to the next: keeping their capacity avoids
// fresh pages (page faults, kernel zeroing) every rebuild. The old pair list's index arrays are
// held here whole while the new list is made (its rows, pieces, bonds and places: two copies of
// those during a build, ~16 B a pair; the histories themselves stay in Pairs::history): faster
// than listing its live pairs compactly, for 15 - 23 B a particle more at the peak (bench/engine/
// README.md, 25 December).
struct RebuildScratch {
  // the list of the last build, swapped out of Pairs while the new one is made (its buffers
  // then take the next list): its rows (CSR by first piece), second pieces (old indices), bonds,
  // history places, rolling history (3 per pair, only with rolling on)
  std::vector<std::uint32_t> old_first, old_j;
  std::vector<std::int32_t> old_bond;
  std::vector<std::uint32_t> old_place;
  std::vector<double> old_roll;
  std::vector<std::uint32_t> new_index;  // per particle: its index in the new order (old -> new)
  std::vector<std::uint32_t> place_dest, place_fresh;  // the history places' new layout
  std::vector<std::uint32_t> cell, order, count, fill;
  std::vector<double> perm_d3, perm_d1;  // one per stride, so capacities stay put
  std::vector<std::uint32_t> perm_u;
  std::vector<std::uint8_t> perm_u8;
  std::vector<std::vector<std::uint32_t>> local_j;  // per thread
  // per thread: one particle's candidates in the pair search, written branch-free (the accepted
  // ones first), sized for the fullest stencil seen
  std::vector<std::vector<std::uint32_t>> local_cand;
  std::vector<std::uint32_t> xstart, xj;            // intact bonds by smaller index
  std::vector<std::uint32_t> bucket_counts;  // stable_bucket's scratch
};

struct Impl {
  ModelParams params;
  Particles p;
  Pairs pairs;
  std::vector<Bond> bonds;
  std::vector<WallState> walls;
  WallCandidates wc;
  StepStats stats;
  double time = 0;
  double dt = 0;
  bool need_rebuild = true;
  bool need_wall_refresh = false;  // a wall moved half the skin, the particles less
  bool built_once = false;
  EnergyReport energy;  // dissipation accumulators (the state parts are computed on demand)
  std::vector<double> damping_work_;  // per particle, this step (energy tracking)
  double max_disp_ = 0;               // largest particle displacement since the last build
  double skin_ = 0;                   // Verlet skin (m), set at each build
  RebuildScratch scratch_;
  // All particles share one radius and one mass (checked at each rebuild): the ball-ball law's
  // constants are then the same for every contact and computed once per pass.
  bool uniform_ = false;
  // Every bond has the same constants (stiffnesses, sizes, strengths; checked bit for bit at each
  // rebuild): the contact pass then reads them once from bonds[0] instead of from every bond.
  bool bonds_share_consts_ = false;
  void check_bond_consts() {  // after any change to the bonds (a build, install_bonds)
    bonds_share_consts_ = !bonds.empty();
    for (std::size_t b = 1; b < bonds.size() && bonds_share_consts_; ++b)
      bonds_share_consts_ = same_bond_consts(bonds[b], bonds[0]);
  }
  // Sleeping soil: on, and the thresholds derived at the last build (ModelParams::sleep).
  bool sleep_on_ = false;
  double sleep_speed_ = 0;         // m/s
  std::uint32_t sleep_steps_ = 0;  // quiet steps before sleeping
  double wake_force_fraction_ = 0;  // of the weight; 0: the force wake rule off
  // Set by the neighbour build, which zeroes the force slots: the next contact pass computes the
  // pairs of two sleeping balls too, so that the force wake rule finds their forces in the slots.
  bool slots_zeroed_ = false;
  void wake_all();                 // any change made through the API wakes every ball
  // Recomputes `deep` for the balls in `changed` (woke, fell asleep, or took their reference
  // force this step) and their partners; all balls when deep_all_stale_ (after a build).
  void update_deep_sleep(const std::vector<std::uint32_t>& changed);
  bool deep_all_stale_ = true;
  // Each thread's particle range [split_[t], split_[t + 1]) in the contact pass and integrate:
  // equal counts, or with sleeping soil equal work (a deep sleeper costs next to nothing, and
  // an even split left one thread waiting while the other integrated the awake soil around the
  // tool: a quarter of a sleeping run). Which thread handles a particle changes no result.
  std::vector<std::size_t> split_;
  void split_work();  // before each step's contact pass
  // The range of thread t of nt (split_ when it was made for nt threads, else equal counts).
  std::pair<std::int64_t, std::int64_t> thread_range(int t, int nt) const;
  std::vector<std::uint8_t> deep_mark_;  // scratch: balls to recompute
  void derive_sleep_thresholds();  // after the step is known (core/integrate.cpp)

  // neighbour/build.cpp
  void rebuild(double extra_cutoff = 0.0);
  // walls/wall_contacts.cpp
  void build_wall_candidates(const std::vector<std::uint32_t>& old_index_of_new);
  void refresh_wall_candidates();
  void wall_forces();
  void update_walls();
  // core/pair_forces.cpp
  void pair_forces();
  // core/integrate.cpp
  void integrate();
  // core/timestep.cpp
  void estimate_timestep();
  double skin() const;
  void step_once();
};

}  // namespace furrow::dem::detail

namespace furrow::dem {
// The public class's pimpl is the engine state itself.
struct Simulation::Impl : detail::Impl {};
}  // namespace furrow::dem
