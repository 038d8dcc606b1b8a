// Grasp records through their JSON line and back: every bit of every double, NaN and
// infinities included (MPI ranks and shard files carry records this way, and the outputs made
// from them must equal those of records simulated in place).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/record_io.hpp"

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

void expect_same(const ff::Pose& a, const ff::Pose& b) {
  for (int i = 0; i < 16; ++i) EXPECT_TRUE(same_bits(a.matrix().data()[i], b.matrix().data()[i])) << i;
}

}  // namespace

TEST(RecordIo, EveryFieldSurvivesBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    ff::GraspRecord r;
    r.outcome = static_cast<ff::Outcome>(trial % 3);
    r.reason = trial % 2 ? "dropped: the object slipped 11.2 mm \"out\"" : "";
    auto pose = [&] {
      ff::Pose X = ff::Pose::Identity();
      X.linear() = Eigen::AngleAxisd(u(rng) * 3, ff::Vec3(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
      X.translation() = ff::Vec3(u(rng), u(rng), u(rng)) * 1e-2;
      return X;
    };
    r.X_OT_grasp = pose();
    r.X_TO_final = pose();
    r.X_WO_final = pose();
    r.error_mm = u(rng) * 1e3;
    r.error_deg = trial == 3 ? std::nan("") : u(rng);
    r.slip_m = trial == 4 ? HUGE_VAL : trial == 5 ? -HUGE_VAL : u(rng) * 1e-7;
    for (int k = 0; k < trial % 5; ++k) {
      ff::Contact c;
      c.body_a = k;
      c.body_b = -1 + k % 3;
      c.p_W = ff::Vec3(u(rng), u(rng), u(rng));
      c.n_W = ff::Vec3(u(rng), u(rng), u(rng)).normalized();
      c.depth_m = std::abs(u(rng)) * 1e-4;
      c.f_a_W = ff::Vec3(u(rng), u(rng), u(rng)) * 50;
      r.contacts_at_hold.push_back(c);
    }
    r.sim_time_s = u(rng) * 5;
    r.wall_ms = std::abs(u(rng)) * 1e4;
    r.steps = trial * 1234567;

    const std::string line = ff::record_to_json_line(r);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    const ff::GraspRecord b = ff::record_from_json_line(line, "test");
    EXPECT_EQ(b.outcome, r.outcome);
    EXPECT_EQ(b.reason, r.reason);
    expect_same(b.X_OT_grasp, r.X_OT_grasp);
    expect_same(b.X_TO_final, r.X_TO_final);
    expect_same(b.X_WO_final, r.X_WO_final);
    for (auto [x, y] : {std::pair{b.error_mm, r.error_mm}, {b.error_deg, r.error_deg}, {b.slip_m, r.slip_m},
                        {b.sim_time_s, r.sim_time_s}, {b.wall_ms, r.wall_ms}})
      EXPECT_TRUE(same_bits(x, y)) << x << " vs " << y;
    EXPECT_EQ(b.steps, r.steps);
    ASSERT_EQ(b.contacts_at_hold.size(), r.contacts_at_hold.size());
    for (std::size_t k = 0; k < b.contacts_at_hold.size(); ++k) {
      const ff::Contact &x = b.contacts_at_hold[k], &y = r.contacts_at_hold[k];
      EXPECT_EQ(x.body_a, y.body_a);
      EXPECT_EQ(x.body_b, y.body_b);
      for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(same_bits(x.p_W[i], y.p_W[i]));
        EXPECT_TRUE(same_bits(x.n_W[i], y.n_W[i]));
        EXPECT_TRUE(same_bits(x.f_a_W[i], y.f_a_W[i]));
      }
      EXPECT_TRUE(same_bits(x.depth_m, y.depth_m));
    }
    // and the line of the copy is the same line
    EXPECT_EQ(ff::record_to_json_line(b), line);
  }
}

TEST(RecordIo, BrokenLinesAreInputErrorsNamingWhere) {
  for (const char* bad : {"", "{", "{\"outcome\": 0}", "[1,2]", "{\"outcome\": 7, \"reason\": \"\"}"}) {
    try {
      ff::record_from_json_line(bad, "shard.jsonl:3");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const ff::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("shard.jsonl:3"), std::string::npos) << e.what();
    }
  }
}
