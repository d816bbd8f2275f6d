// Per-bone target length factors from the scene (Bone::lengthScale: an own character's rest
// lengths over the capture's): the same bone targets as the user's scale, and a rig of mixed
// proportions solves to every bone's own length.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "api/solver_codec.h"
#include "solver/metrics.h"
#include "solver/retarget.h"
#include "solver/terms/capsule_term.h"
#include "solver/terms/distance_terms.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
// mean over frames of |length - target| / target, per bone
std::vector<double> perBoneError(const SceneInput& s, const Targets& tg, const std::vector<double>& p) {
  std::vector<double> e(s.bones.size(), 0.0);
  for (int f = 0; f < s.frames; f++)
    for (size_t i = 0; i < s.bones.size(); i++) {
      const double* a = &p[(size_t(f) * s.vertices + s.bones[i].a) * 3];
      const double* b = &p[(size_t(f) * s.vertices + s.bones[i].b) * 3];
      const double l =
          std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      e[i] += std::abs(l - tg.boneLength[i]) / tg.boneLength[i] / s.frames;
    }
  return e;
}
}  // namespace

TEST(LengthScale, SceneFactorsReachTheSameBoneLengthsAsTheUsersScale) {
  const SceneInput plain = fixture::twoCharacterScene();
  SceneInput own = plain;
  for (Bone& b : own.bones) b.lengthScale = 1.2;
  Retargeter rUser(plain), rOwn(own);
  Settings user, mine;
  user.scale = {1.2, 1.2};
  mine.scale = {1.0, 1.0};
  // without contacts: those keep the capture's gap times the user's scale only
  // (ContactsScaleByTheUsersScaleNotTheRigs), so the two solves differ there by design
  user.weights.contact = mine.weights.contact = 0;
  const RetargetResult a = rUser.run(user), b = rOwn.run(mine);
  const Targets ta = makeTargets(plain, rUser.preprocessed(), user), tb = makeTargets(own, rOwn.preprocessed(), mine);
  for (size_t i = 0; i < plain.bones.size(); i++) EXPECT_DOUBLE_EQ(ta.boneLength[i], tb.boneLength[i]);
  EXPECT_EQ(ta.naive, tb.naive) << "the naive retarget stands the hips as high";
  // the capsules keep their radii (given for the target rig), so collisions differ a little
  const std::vector<double> ea = perBoneError(plain, ta, a.positions), eb = perBoneError(own, tb, b.positions);
  const Metrics ma = measure(plain, rUser.preprocessed(), ta, a.positions.data());
  const Metrics mb = measure(own, rOwn.preprocessed(), tb, b.positions.data());
  EXPECT_NEAR(mb.boneErrorPct, ma.boneErrorPct, 0.1) << "percent";
  for (size_t i = 0; i < ea.size(); i++) EXPECT_NEAR(eb[i], ea[i], 0.01) << "bone " << i;
}

// The fixture's own figures are the yardstick: its procedural bones stretch in the reference
// itself, so a scaled fixture ends at about 1 % bone error where the CMU takes end at 0.1-0.3 %.
TEST(LengthScale, MixedProportionsReachEveryBonesOwnTarget) {
  const SceneInput plain = fixture::twoCharacterScene();
  SceneInput s = plain;
  const double bySegment[2][kSegmentCount] = {{1.0, 1.1, 1.25, 0.9}, {0.95, 0.9, 0.8, 1.15}};
  for (Bone& b : s.bones) b.lengthScale = bySegment[b.character][b.segment];
  Retargeter r(s), rUser(plain);
  Settings st, user;
  st.scale = user.scale = {1.0, 1.0};
  // the bones compared without contacts (ContactsScaleByTheUsersScaleNotTheRigs); the contacts
  // measured on a solve with them
  Settings withContacts = st;
  st.weights.contact = user.weights.contact = 0;
  for (int c = 0; c < 2; c++)
    user.segmentScale.push_back({bySegment[c][0], bySegment[c][1], bySegment[c][2], bySegment[c][3]});
  const RetargetResult res = r.run(st), resUser = rUser.run(user);
  const Targets tg = makeTargets(s, r.preprocessed(), st), tu = makeTargets(plain, rUser.preprocessed(), user);
  for (size_t i = 0; i < s.bones.size(); i++) {
    EXPECT_DOUBLE_EQ(tg.boneLength[i], r.preprocessed().boneLength[i] * s.bones[i].lengthScale);
    EXPECT_DOUBLE_EQ(tg.boneLength[i], tu.boneLength[i]);
  }
  const Metrics m = measure(s, r.preprocessed(), tg, res.positions.data());
  const Metrics mu = measure(plain, rUser.preprocessed(), tu, resUser.positions.data());
  const Metrics naive = measure(s, r.preprocessed(), tg, tg.naive.data());
  // the same scaling by segment scales, and a uniform +-20 % (the benchmark's hardest) of the fixture
  Settings uniform;
  uniform.scale = {1.2, 0.8};
  const RetargetResult resUniform = rUser.run(uniform);
  const Targets tUniform = makeTargets(plain, rUser.preprocessed(), uniform);
  const Metrics mUniform = measure(plain, rUser.preprocessed(), tUniform, resUniform.positions.data());
  std::printf("bone error: lengthScale %.3f %%, segment scales %.3f %%, uniform +-20 %% %.3f %%, naive %.3f %%\n",
              m.boneErrorPct, mu.boneErrorPct, mUniform.boneErrorPct, naive.boneErrorPct);
  EXPECT_NEAR(m.boneErrorPct, mu.boneErrorPct, 0.1) << "percent";
  // 1.7: the uniform yardstick fell from 0.90 to 0.82 % when capsule pairs stopped being held at
  // their grown reference distance (capsule_term.h); the mixed case stayed at 1.30 %
  EXPECT_LT(m.boneErrorPct, 1.7 * mUniform.boneErrorPct) << "percent";
  const std::vector<double> e = perBoneError(s, tg, res.positions), eu = perBoneError(plain, tu, resUser.positions);
  const std::vector<double> eUniform = perBoneError(plain, tUniform, resUniform.positions);
  const double worstUniform = *std::max_element(eUniform.begin(), eUniform.end());
  std::printf("worst bone: lengthScale %.4f, segment scales %.4f, uniform %.4f\n",
              *std::max_element(e.begin(), e.end()), *std::max_element(eu.begin(), eu.end()), worstUniform);
  for (size_t i = 0; i < e.size(); i++) {
    EXPECT_NEAR(e[i], eu[i], 0.01) << "bone " << i;
    EXPECT_LT(e[i], 1.5 * worstUniform) << "bone " << i;
  }
  const Metrics mc = measure(s, r.preprocessed(), tg, r.run(withContacts).positions.data());
  EXPECT_LT(mc.contactErrorMm, naive.contactErrorMm);
}

TEST(LengthScale, TheSceneBufferCarriesItAndReadsOldBuffersAsOne) {
  SceneInput s = fixture::twoCharacterScene(4);
  for (size_t i = 0; i < s.bones.size(); i++) s.bones[i].lengthScale = 1.0 + 0.01 * double(i);
  std::vector<uint8_t> bytes = encodeScene(s);
  ASSERT_EQ(std::string(bytes.begin(), bytes.begin() + 8), "DUETSCN2");
  const SceneInput back = decodeScene(bytes.data(), bytes.size());
  for (size_t i = 0; i < s.bones.size(); i++) EXPECT_EQ(back.bones[i].lengthScale, s.bones[i].lengthScale);
  // the same scene as version 1: no lengthScale after each bone's mass
  std::vector<uint8_t> v1(bytes.begin(), bytes.end());
  std::copy_n("DUETSCN1", 8, v1.begin());
  const size_t bonesAt = 8 + 16 + 16 + s.positions.size() * 8 + s.vertices * 4;
  for (size_t i = s.bones.size(); i-- > 0;) {
    const size_t at = bonesAt + i * 40 + 32;
    v1.erase(v1.begin() + at, v1.begin() + at + 8);
  }
  const SceneInput old = decodeScene(v1.data(), v1.size());
  ASSERT_EQ(old.bones.size(), s.bones.size());
  for (const Bone& b : old.bones) EXPECT_EQ(b.lengthScale, 1.0);
  EXPECT_EQ(old.positions, s.positions);
}

// A rig's capsules (its skin) are fatter than the capture's: the scene carries the capture's own
// radii (section CRAD), and a pair may overlap on the rigs as deep as the capture has it, no deeper.
TEST(LengthScale, TheCaptureRadiiCrossInTheSceneAndBoundTheAllowedOverlap) {
  SceneInput s = fixture::twoCharacterScene(4);
  const SceneInput plain = decodeScene(encodeScene(s).data(), encodeScene(s).size());
  for (const Bone& b : plain.bones) EXPECT_LT(b.captureRadius, 0) << "no section: the radius stands for it";
  for (size_t i = 0; i < s.bones.size(); i++) s.bones[i].captureRadius = 0.5 * s.bones[i].radius + 0.001 * double(i);
  const std::vector<uint8_t> bytes = encodeScene(s);
  const SceneInput back = decodeScene(bytes.data(), bytes.size());
  for (size_t i = 0; i < s.bones.size(); i++) EXPECT_EQ(back.bones[i].captureRadius, s.bones[i].captureRadius);
  std::vector<uint8_t> bad(bytes);
  bad[bad.size() - 8 * s.bones.size() - 4] ^= 1;  // the bone count of section CRAD
  EXPECT_THROW(decodeScene(bad.data(), bad.size()), std::invalid_argument);
  // capture radii 0.05 + 0.05 at 0.07 apart: 3 cm of the capture's own overlap; rig radii 0.1 + 0.1
  EXPECT_NEAR(allowedCapsuleDistance(0.2, 0.1, 0.07), 0.17, 1e-12);
  EXPECT_NEAR(allowedCapsuleDistance(0.2, 0.1, 0.3), 0.2, 1e-12);    // apart in the capture: the rig's sum
  EXPECT_NEAR(allowedCapsuleDistance(0.1, 0.1, 0.07), 0.07, 1e-12);  // no rig: min(r1 + r2, d_ref), as before
  EXPECT_EQ(allowedCapsuleDistance(0.05, 0.2, 0.0), 0.0);
}

// Contacts keep the capture's distance times the user's scale: a target rig's proportions
// (lengthScale) move its joints, not the gap between two performers (metrics.h measures that gap
// against the capture's); with lengthScale 1 the contacts scale as before.
TEST(LengthScale, ContactsScaleByTheUsersScaleNotTheRigs) {
  SceneInput s = fixture::twoCharacterScene();
  for (Bone& b : s.bones) b.lengthScale = 1.4;
  Retargeter r(s);
  Settings st;
  st.scale = {1.1, 0.9};
  const Targets tg = makeTargets(s, r.preprocessed(), st);
  for (int v = 0; v < s.vertices; v++) {
    const double user = st.scale[s.vertexCharacter[v]];
    EXPECT_NEAR(tg.contactScale[v], user, 1e-12) << "vertex " << v;
    EXPECT_NEAR(tg.vertexScale[v], 1.4 * user, 1e-12) << "vertex " << v;
  }
  const Targets plain =
      makeTargets(fixture::twoCharacterScene(), Retargeter(fixture::twoCharacterScene()).preprocessed(), st);
  for (int v = 0; v < s.vertices; v++) EXPECT_DOUBLE_EQ(plain.contactScale[v], plain.vertexScale[v]) << "vertex " << v;
}

// Where a rig's capsules need more room than the capture's segments leave (fatter skins), the
// contacts between those bones' vertices give way by the difference (distance_terms.h): at the
// capture's own poses the contact energy is then above zero; without a rig (capture radii the
// radii) the contacts keep the capture's distance exactly, and the capsules' floor is that distance.
TEST(LengthScale, ContactsGiveWayWhereTheRigsCapsulesNeedMoreRoom) {
  auto contactEnergyAtReference = [](const SceneInput& s) {
    Retargeter r(s);
    Settings st;
    st.scale = {1.0, 1.0};
    const Targets tg = makeTargets(s, r.preprocessed(), st);
    std::vector<ProblemNode> nodes;
    for (int f = 0; f < s.frames; f++) nodes.push_back({f, true});
    ProblemState state(SolveContext{&s, &r.preprocessed(), &st, &tg, nullptr}, nodes, s.positions.data());
    size_t contacts = 0;
    for (const auto& perFrame : r.preprocessed().contacts) contacts += perFrame.size();
    EXPECT_GT(contacts, 0u) << "the fixture's performers come close";
    ContactTerm term(st);
    return term.energy(state);
  };
  SceneInput plain = fixture::twoCharacterScene(8);
  EXPECT_NEAR(contactEnergyAtReference(plain), 0.0, 1e-18) << "no rig: the capture's own distances";
  SceneInput fat = plain;
  for (Bone& b : fat.bones) {
    b.captureRadius = b.radius;
    b.radius *= 3;
  }
  EXPECT_GT(contactEnergyAtReference(fat), 1e-6) << "rig skins 3x the capture's: the contacts move apart";
}
