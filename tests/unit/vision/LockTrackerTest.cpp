#include <algorithm>

#include <gtest/gtest.h>

#include "vision/LockTracker.h"

using namespace lasergrasp::core;

namespace {

Detection object(ObjectKind kind, cv::Rect2f box, float score = 0.9f) {
    Detection d;
    d.kind = kind;
    d.box = box;
    d.score = score;
    return d;
}

Detection laserAt(float x, float y) {
    Detection d;
    d.box = {x - 3, y - 3, 6, 6};
    d.score = 1.0f;
    d.laser = true;
    return d;
}

const cv::Rect2f kCupBox{100, 100, 80, 100};
const cv::Rect2f kBallBox{300, 120, 60, 60};

Detections scene(std::optional<cv::Point2f> laser) {
    Detections d;
    d.objects = {object(ObjectKind::Cup, kCupBox), object(ObjectKind::Ball, kBallBox)};
    if (laser) d.laser = laserAt(laser->x, laser->y);
    return d;
}

bool has(const LockState& s, LockEvent e) {
    return std::find(s.events.begin(), s.events.end(), e) != s.events.end();
}

ParameterSet dwell(int lock, int release) {
    ParameterSet p;
    p.set(param::vision_lock_dwell_frames, lock);
    p.set(param::vision_lock_release_frames, release);
    return p;
}

}  // namespace

TEST(LockTracker, LocksAfterTheDwellAndSaysSo) {
    LockTracker t(dwell(3, 2));
    EXPECT_EQ(t.update(scene(cv::Point2f(140, 150))).status, "locking: cup 1/3");
    EXPECT_FALSE(t.state().locked);
    EXPECT_EQ(t.state().dwellNeeded, 3);  // the display's progress is dwell / dwellNeeded
    t.update(scene(cv::Point2f(141, 151)));
    const LockState& s = t.update(scene(cv::Point2f(139, 149)));
    EXPECT_TRUE(s.locked);
    EXPECT_TRUE(has(s, LockEvent::Locked));
    ASSERT_TRUE(s.target);
    EXPECT_EQ(*s.target->kind, ObjectKind::Cup);
    EXPECT_EQ(s.status, "locked: cup 0.90");
    EXPECT_FALSE(has(t.update(scene(cv::Point2f(140, 150))), LockEvent::Locked)) << "once only";
    t.reset();
    EXPECT_EQ(t.state().dwellNeeded, 3);
}

TEST(LockTracker, HysteresisKeepsTheLockThroughShortDropoutsAndReleasesAfterM) {
    LockTracker t(dwell(2, 3));
    t.update(scene(cv::Point2f(140, 150)));
    t.update(scene(cv::Point2f(140, 150)));
    ASSERT_TRUE(t.state().locked);
    const LockState& lost = t.update(scene(std::nullopt));
    EXPECT_TRUE(lost.locked) << "one frame without the laser must not unlock";
    EXPECT_TRUE(has(lost, LockEvent::LaserLost));
    EXPECT_EQ(lost.status, "locked: cup 0.90 (no laser 1/3)");
    EXPECT_TRUE(has(t.update(scene(cv::Point2f(140, 150))), LockEvent::LaserFound));
    EXPECT_EQ(t.state().misses, 0) << "the laser came back on the cup";
    t.update(scene(std::nullopt));
    t.update(scene(std::nullopt));
    const LockState& released = t.update(scene(std::nullopt));
    EXPECT_FALSE(released.locked);
    EXPECT_TRUE(has(released, LockEvent::Unlocked));
    EXPECT_EQ(released.status, "no laser");
}

TEST(LockTracker, LaserOnTheTableOrOnAnObjectEdgeDoesNotLock) {
    LockTracker t(dwell(1, 1));
    EXPECT_EQ(t.update(scene(cv::Point2f(250, 300))).status, "laser on the table");
    EXPECT_FALSE(t.state().locked);
    // The laser box straddles the cup's right edge by more than the margin.
    EXPECT_FALSE(t.update(scene(cv::Point2f(180, 150))).locked);
}

TEST(LockTracker, ADotRestingOnTheLockedObjectsEdgeHoldsTheLockInTheWiderMargin) {
    ParameterSet params = dwell(1, 2);  // margin 2 px, hold margin 2 px more
    LockTracker t(params);
    ASSERT_TRUE(t.update(scene(cv::Point2f(178, 150))).locked);
    // The dot jitters across the cup's right edge (180): its box sticks out 2.5 to 3.5 px.
    for (const float x : {179.5f, 180.5f, 179.5f, 180.5f, 180.5f}) {
        EXPECT_EQ(t.update(scene(cv::Point2f(x, 150))).misses, 0) << x;
    }
    EXPECT_TRUE(t.state().locked);
    // 5 px out is beyond the hold margin too: released after the release frames.
    t.update(scene(cv::Point2f(182, 150)));
    EXPECT_FALSE(t.update(scene(cv::Point2f(182, 150))).locked);
    // Unlocked, the same jitter does not lock: the wider margin is only for holding.
    EXPECT_FALSE(t.update(scene(cv::Point2f(180.5f, 150))).locked);

    params.set(param::vision_lock_hold_margin_px, 0.0);  // one margin: the jitter counts misses
    LockTracker single(params);
    single.update(scene(cv::Point2f(178, 150)));
    EXPECT_EQ(single.update(scene(cv::Point2f(180.5f, 150))).misses, 1);
}

TEST(LockTracker, SmallestContainingBoxWinsForNestedBoxes) {
    Detections d;
    d.objects = {object(ObjectKind::Toy, {50, 50, 300, 300}),
                 object(ObjectKind::Spoon, {100, 100, 40, 120})};
    d.laser = laserAt(120, 150);
    const auto under = objectUnderLaser(d, 2.0f);
    ASSERT_TRUE(under);
    EXPECT_EQ(*under->kind, ObjectKind::Spoon);
    d.laser = laserAt(250, 250);
    EXPECT_EQ(*objectUnderLaser(d, 2.0f)->kind, ObjectKind::Toy);
}

TEST(LockTracker, ABoxWhosePointsHoldTheDotWinsOverASmallerOneItMerelyLiesIn) {
    // A spoon lying across the toy: the dot inside both boxes is on the toy's surface.
    Detections d;
    d.objects = {object(ObjectKind::Toy, {50, 50, 300, 300}),
                 object(ObjectKind::Spoon, {100, 100, 40, 120})};
    d.objects[0].holdsLaser = true;
    d.laser = laserAt(120, 150);
    EXPECT_EQ(*objectUnderLaser(d, 2.0f)->kind, ObjectKind::Toy);
    // Holding the dot is no licence to lock a box the dot is outside of.
    d.objects[0].holdsLaser = false;
    d.objects[1].holdsLaser = true;
    d.laser = laserAt(250, 250);
    EXPECT_EQ(*objectUnderLaser(d, 2.0f)->kind, ObjectKind::Toy);
}

TEST(LockTracker, TheLaserHeldOnAnotherObjectForTheDwellMovesTheLockThere) {
    LockTracker t(dwell(2, 4));
    t.update(scene(cv::Point2f(140, 150)));
    t.update(scene(cv::Point2f(140, 150)));
    ASSERT_EQ(*t.state().target->kind, ObjectKind::Cup);
    t.update(scene(cv::Point2f(330, 150)));
    EXPECT_TRUE(t.state().locked);
    EXPECT_EQ(t.state().status, "locked: cup 0.90 (laser elsewhere 1/4)");
    const LockState& s = t.update(scene(cv::Point2f(330, 150)));
    ASSERT_TRUE(s.locked) << "moved after the dwell (2), not released after 4 and dwelt again";
    EXPECT_EQ(*s.target->kind, ObjectKind::Ball);
    EXPECT_TRUE(has(s, LockEvent::Unlocked));
    EXPECT_TRUE(has(s, LockEvent::Locked));
    EXPECT_EQ(s.status, "locked: ball 0.90");
}

TEST(LockTracker, AFlickerBetweenTwoObjectsKeepsTheLockWhereItWas) {
    LockTracker t(dwell(2, 3));
    t.update(scene(cv::Point2f(140, 150)));
    t.update(scene(cv::Point2f(140, 150)));
    for (int i = 0; i < 6; ++i) {
        t.update(scene(cv::Point2f(330, 150)));
        const LockState& s = t.update(scene(cv::Point2f(140, 150)));
        ASSERT_TRUE(s.locked);
        EXPECT_EQ(*s.target->kind, ObjectKind::Cup) << "one frame on the ball is no dwell";
    }
}

TEST(LockTracker, DwellRestartsWhenTheCandidateChanges) {
    LockTracker t(dwell(3, 2));
    t.update(scene(cv::Point2f(140, 150)));
    t.update(scene(cv::Point2f(140, 150)));
    EXPECT_EQ(t.update(scene(cv::Point2f(330, 150))).dwell, 1);
    EXPECT_FALSE(t.state().locked);
    t.reset();
    EXPECT_EQ(t.state().dwell, 0);
}
