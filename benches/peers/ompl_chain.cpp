// OMPL's planar-chain benchmarks as OMPL's demos set them up, the peer of
// `planar plan` on the horn, corridor and constricted scenes (issue 20,
// item 6). Built against the system OMPL (Debian's libompl-dev, 1.5.2) and
// run by benches/scripts/ompl_chain_compare.py; not part of `cargo test`.
//
// Usage: ompl_chain PROBLEM N COLLISION PLANNER RUNS TIMEOUT_S SEED [PATHS]
//   PROBLEM:   horn | corridor | constricted
//   N:         the number of links (the chain has unit length)
//   COLLISION: self (the demo's checker: walls and the chain's
//              self-intersection) | walls (the same checker without the
//              self-intersection test)
//   PLANNER:   kpiece | stride | rrtconnect (OMPL's defaults throughout)
//   RUNS:      how many runs, one after another in this process (a fresh
//              planner and no solution paths at the start of each)
//   TIMEOUT_S: the solve budget of each run, seconds
//   SEED:      ompl::RNG::setSeed, before anything is built
//   PATHS:     optional file: every exactly solved run's simplified path,
//              "run,state,q1_deg,...,qN_deg" with a header line, joint
//              angles in degrees; consecutive rows are joined by straight
//              joint-space motions (on the horn the angles are unwrapped
//              along the path, OMPL's short way round; OMPL itself holds
//              them in [-180, 180))
// Prints one line per run:
//   run I STATUS SOLVE_S SIMPLIFY_S STATES DENSE
// STATUS is exact, approximate, none or hung (the solve ran 10 s past its
// budget without returning: the line is the last, the exit code 3); SOLVE_S the wall time of
// SimpleSetup::solve (the planner's solve: what Benchmark records as
// "time"), SIMPLIFY_S that of SimpleSetup::simplifySolution() (Benchmark's
// "simplification time"), STATES the simplified path's state count, DENSE
// "ok" when every motion of the simplified path is also valid checked 100
// times more finely than OMPL's motion validator checks it, "bad" when not
// ("-" without an exact solution). Nothing but the two calls is timed.
//
// What is OMPL's, transcribed (BSD licence, Rice University; authors Bryant
// Gipson, Mark Moll and Ryan Luna) from the OMPL 1.5.2 sources:
// - horn: demos/KinematicChain.h and demos/KinematicChainBenchmark.cpp.
//   KinematicChainSpace (RealVectorStateSpace in [-pi, pi]^N whose bounds
//   wrap, interpolation the short way round each joint, the workspace
//   distance), KinematicChainProjector (a random projection to
//   max(2, ceil(ln N)) dimensions, KPIECE1's projection), the validity
//   checker (the links and a 0.001 tip segment as segments, every pair
//   tested, every segment against the environment), createHornEnvironment(N,
//   ln(N) / N), start (0, pi/N, ..., pi/N), goal (pi - 0.001, 0, ..., 0) as
//   a GoalState, the default state validity checking resolution (0.01 of
//   the space's maximum extent).
// - corridor, constricted: demos/PlanarManipulator/ (PlanarManipulatorDemo,
//   PlanarManipulatorPolyWorld.h, PolyWorld, PlanarManipulator's FK and
//   FABRIK, PlanarManipulatorIKGoal, PlanarManipulatorCollisionChecker).
//   A RealVectorStateSpace in [-pi, pi]^N (no wrap), joints 1e-7 at the
//   start, a GoalLazySamples goal sampling FABRIK solutions for the end
//   point's position (orientation free, threshold 1e-3), state validity
//   checking resolution 0.001 as the demo sets it.
// What differs from the demos: runs are timed by this file (steady_clock
// around the two calls) instead of ompl::tools::Benchmark, whose "time" is
// the same solve call; each run has a fresh planner (set up before the
// clock starts; Benchmark clears one planner between runs); the walls-only
// variant is not in the demos; a corridor/constricted run gets a fresh goal whose
// sampling thread starts just before its solve (the demo's Benchmark shares
// one goal, sampling in the background since its construction, across all
// runs); environment files are not written.

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalLazySamples.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Dense>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

// State validity checks made during a solve (goal sampling threads included).
static std::atomic<long> g_checks(0);

namespace {

const double PI = M_PI;

// ---------------------------------------------------------------------------
// The horn: demos/KinematicChain.h
// ---------------------------------------------------------------------------

struct Segment {
    Segment(double p0_x, double p0_y, double p1_x, double p1_y) : x0(p0_x), y0(p0_y), x1(p1_x), y1(p1_y) {}
    double x0, y0, x1, y1;
};

using Environment = std::vector<Segment>;

class KinematicChainProjector : public ob::ProjectionEvaluator {
public:
    explicit KinematicChainProjector(const ob::StateSpace *space) : ob::ProjectionEvaluator(space) {
        int dimension = std::max(2, (int)ceil(log((double)space->getDimension())));
        projectionMatrix_.computeRandom(space->getDimension(), dimension);
    }
    unsigned int getDimension() const override { return projectionMatrix_.mat.rows(); }
    void project(const ob::State *state, Eigen::Ref<Eigen::VectorXd> projection) const override {
        std::vector<double> v(space_->getDimension());
        space_->copyToReals(v, state);
        projectionMatrix_.project(&v[0], projection);
    }

protected:
    ob::ProjectionMatrix projectionMatrix_;
};

class KinematicChainSpace : public ob::RealVectorStateSpace {
public:
    KinematicChainSpace(unsigned int numLinks, double linkLength, Environment *env)
        : ob::RealVectorStateSpace(numLinks), linkLength_(linkLength), environment_(env) {
        ob::RealVectorBounds bounds(numLinks);
        bounds.setLow(-PI);
        bounds.setHigh(PI);
        setBounds(bounds);
    }

    void registerProjections() override {
        registerDefaultProjection(std::make_shared<KinematicChainProjector>(this));
    }

    double distance(const ob::State *state1, const ob::State *state2) const override {
        const auto *cstate1 = state1->as<StateType>();
        const auto *cstate2 = state2->as<StateType>();
        double theta1 = 0., theta2 = 0., dx = 0., dy = 0., dist = 0.;
        for (unsigned int i = 0; i < dimension_; ++i) {
            theta1 += cstate1->values[i];
            theta2 += cstate2->values[i];
            dx += cos(theta1) - cos(theta2);
            dy += sin(theta1) - sin(theta2);
            dist += sqrt(dx * dx + dy * dy);
        }
        return dist * linkLength_;
    }

    void enforceBounds(ob::State *state) const override {
        auto *statet = state->as<StateType>();
        for (unsigned int i = 0; i < dimension_; ++i) {
            double v = fmod(statet->values[i], 2.0 * PI);
            if (v < -PI)
                v += 2.0 * PI;
            else if (v >= PI)
                v -= 2.0 * PI;
            statet->values[i] = v;
        }
    }

    bool equalStates(const ob::State *state1, const ob::State *state2) const override {
        bool flag = true;
        const auto *cstate1 = state1->as<StateType>();
        const auto *cstate2 = state2->as<StateType>();
        for (unsigned int i = 0; i < dimension_ && flag; ++i)
            flag &= fabs(cstate1->values[i] - cstate2->values[i]) < std::numeric_limits<double>::epsilon() * 2.0;
        return flag;
    }

    void interpolate(const ob::State *from, const ob::State *to, const double t, ob::State *state) const override {
        const auto *fromt = from->as<StateType>();
        const auto *tot = to->as<StateType>();
        auto *statet = state->as<StateType>();
        for (unsigned int i = 0; i < dimension_; ++i) {
            double diff = tot->values[i] - fromt->values[i];
            if (fabs(diff) <= PI)
                statet->values[i] = fromt->values[i] + diff * t;
            else {
                if (diff > 0.0)
                    diff = 2.0 * PI - diff;
                else
                    diff = -2.0 * PI - diff;
                statet->values[i] = fromt->values[i] - diff * t;
                if (statet->values[i] > PI)
                    statet->values[i] -= 2.0 * PI;
                else if (statet->values[i] < -PI)
                    statet->values[i] += 2.0 * PI;
            }
        }
    }

    double linkLength() const { return linkLength_; }
    const Environment *environment() const { return environment_; }

protected:
    double linkLength_;
    Environment *environment_;
};

class KinematicChainValidityChecker : public ob::StateValidityChecker {
public:
    KinematicChainValidityChecker(const ob::SpaceInformationPtr &si, bool selfCollision)
        : ob::StateValidityChecker(si), selfCollision_(selfCollision) {}

    bool isValid(const ob::State *state) const override {
        g_checks.fetch_add(1, std::memory_order_relaxed);
        const auto *space = si_->getStateSpace()->as<KinematicChainSpace>();
        const auto *s = state->as<KinematicChainSpace::StateType>();
        unsigned int n = si_->getStateDimension();
        Environment segments;
        double linkLength = space->linkLength();
        double theta = 0., x = 0., y = 0., xN, yN;
        segments.reserve(n + 1);
        for (unsigned int i = 0; i < n; ++i) {
            theta += s->values[i];
            xN = x + cos(theta) * linkLength;
            yN = y + sin(theta) * linkLength;
            segments.emplace_back(x, y, xN, yN);
            x = xN;
            y = yN;
        }
        xN = x + cos(theta) * 0.001;
        yN = y + sin(theta) * 0.001;
        segments.emplace_back(x, y, xN, yN);
        // The demo: selfIntersectionTest(segments) && environmentIntersectionTest(...).
        return (!selfCollision_ || selfIntersectionTest(segments)) &&
               environmentIntersectionTest(segments, *space->environment());
    }

private:
    bool selfIntersectionTest(const Environment &env) const {
        for (unsigned int i = 0; i < env.size(); ++i)
            for (unsigned int j = i + 1; j < env.size(); ++j)
                if (intersectionTest(env[i], env[j])) return false;
        return true;
    }
    bool environmentIntersectionTest(const Environment &env0, const Environment &env1) const {
        for (const auto &i : env0)
            for (const auto &j : env1)
                if (intersectionTest(i, j)) return false;
        return true;
    }
    bool intersectionTest(const Segment &s0, const Segment &s1) const {
        double s10_x = s0.x1 - s0.x0;
        double s10_y = s0.y1 - s0.y0;
        double s32_x = s1.x1 - s1.x0;
        double s32_y = s1.y1 - s1.y0;
        double denom = s10_x * s32_y - s32_x * s10_y;
        if (fabs(denom) < std::numeric_limits<double>::epsilon()) return false;  // Collinear
        bool denomPositive = denom > 0;
        double s02_x = s0.x0 - s1.x0;
        double s02_y = s0.y0 - s1.y0;
        double s_numer = s10_x * s02_y - s10_y * s02_x;
        if ((s_numer < std::numeric_limits<float>::epsilon()) == denomPositive) return false;
        double t_numer = s32_x * s02_y - s32_y * s02_x;
        if ((t_numer < std::numeric_limits<float>::epsilon()) == denomPositive) return false;
        if (((s_numer - denom > -std::numeric_limits<float>::epsilon()) == denomPositive) ||
            ((t_numer - denom > std::numeric_limits<float>::epsilon()) == denomPositive))
            return false;
        return true;
    }

    bool selfCollision_;
};

Environment createHornEnvironment(unsigned int d, double eps) {
    std::vector<Segment> env;
    double w = 1. / (double)d, x = w, y = -eps, xN, yN, theta = 0., scale = w * (1. + PI * eps);
    for (unsigned int i = 0; i < d - 1; ++i) {
        theta += PI / (double)d;
        xN = x + cos(theta) * scale;
        yN = y + sin(theta) * scale;
        env.emplace_back(x, y, xN, yN);
        x = xN;
        y = yN;
    }
    theta = 0.;
    x = w;
    y = eps;
    scale = w * (1.0 - PI * eps);
    for (unsigned int i = 0; i < d - 1; ++i) {
        theta += PI / d;
        xN = x + cos(theta) * scale;
        yN = y + sin(theta) * scale;
        env.emplace_back(x, y, xN, yN);
        x = xN;
        y = yN;
    }
    return env;
}

// ---------------------------------------------------------------------------
// Corridor and constricted: demos/PlanarManipulator/
// ---------------------------------------------------------------------------

using Point = std::pair<double, double>;

bool cmpDouble(double a, double b, const double eps = 1e-12) { return fabs(a - b) < eps; }
bool equalPoints(Point p0, Point p1) { return cmpDouble(p0.first, p1.first) && cmpDouble(p0.second, p1.second); }

int turn(Point p, Point q, Point r) {
    const double orn = (q.first - p.first) * (r.second - p.second) - (r.first - p.first) * (q.second - p.second);
    if (orn < 0.0) return -1;
    if (orn > 0.0) return 1;
    return 0;
}

double sqrDistance(Point p1, Point p2) {
    const double dx = p2.first - p1.first;
    const double dy = p2.second - p1.second;
    return dx * dx + dy * dy;
}

class ConvexPolygon {
public:
    explicit ConvexPolygon(const std::vector<Point> &coords) {
        size_t left_idx = 0;
        for (size_t i = 1; i < coords.size(); ++i) {
            if (coords[i].first < coords[left_idx].first)
                left_idx = i;
            else if (coords[i].first == coords[left_idx].first) {
                if (coords[i].second < coords[left_idx].second) left_idx = i;
            }
        }
        coordinates_.push_back(coords[left_idx]);
        for (size_t i = 0; i < coordinates_.size(); ++i) {
            const Point p = coordinates_[i];
            Point q(p);
            for (size_t j = 0; j < coords.size(); ++j) {
                const int t = turn(p, q, coords[j]);
                if (t == -1 || (t == 0 && sqrDistance(p, coords[j]) > sqrDistance(p, q))) q = coords[j];
            }
            if (!equalPoints(q, coordinates_[0])) coordinates_.push_back(q);
        }
    }
    size_t numPoints() const { return coordinates_.size(); }
    Point operator[](size_t i) const { return coordinates_[i]; }
    bool inside(Point point) const {
        size_t i, j;
        bool c = false;
        for (i = 0, j = coordinates_.size() - 1; i < coordinates_.size(); j = i++) {
            if (((coordinates_[i].second > point.second) != (coordinates_[j].second > point.second)) &&
                (point.first < (coordinates_[j].first - coordinates_[i].first) * (point.second - coordinates_[i].second) /
                                       (coordinates_[j].second - coordinates_[i].second) +
                                   coordinates_[i].first))
                c = !c;
        }
        return c;
    }

private:
    std::vector<Point> coordinates_;
};

struct PolyWorld {
    std::pair<double, double> xBounds, yBounds;
    std::vector<ConvexPolygon> obstacles;
    bool outOfBounds(Point p) const {
        return p.first <= xBounds.first || p.first >= xBounds.second || p.second <= yBounds.first ||
               p.second >= yBounds.second;
    }
};

PolyWorld createCorridorProblem(int n, Eigen::Affine2d &basePose, Eigen::Affine2d &goalPose) {
    const double minX = 0, minY = 0, maxX = 1.25, maxY = 1.25;
    PolyWorld world{{minX, maxX}, {minY, maxY}, {}};
    const double len = 1.0 / n;
    const double gap = len * (1.1 * PI + log(n) / (double)n);
    const double w = ((maxX - minX) * 0.50) - gap;
    const double h1 = minY + gap;
    const double h2 = maxY - gap;
    world.obstacles.emplace_back(std::vector<Point>{{minX, h1}, {minX + w, h1}, {minX + w, h2}, {minX, h2}});
    world.obstacles.emplace_back(
        std::vector<Point>{{minX + w + gap, h1}, {maxX, h1}, {maxX, h2}, {minX + w + gap, h2}});
    basePose = Eigen::Affine2d::Identity();
    basePose.translation()(1) = gap / 2.0;
    goalPose = Eigen::Affine2d::Identity();
    goalPose.translation()(0) = (w + gap) * 0.95;
    goalPose.translation()(1) = std::min(4.0 * gap, 0.50);
    return world;
}

PolyWorld createConstrictedProblem(int n, Eigen::Affine2d &basePose, Eigen::Affine2d &goalPose) {
    PolyWorld world{{0, 1.25}, {0, 1.25}, {}};
    const double gap = (log10(n) / (double)n) * 2.0;
    const double inner_gap = 1.0 / n;
    const double robot_y = 0.5;
    const double ymax = 1.25;
    const double lower_interior_y = robot_y - inner_gap;
    const double upper_interior_y = robot_y + inner_gap;
    world.obstacles.emplace_back(std::vector<Point>{{0, 0}, {0.5, 0}, {0.5, lower_interior_y}, {0, lower_interior_y}});
    world.obstacles.emplace_back(
        std::vector<Point>{{0, upper_interior_y}, {0.5, upper_interior_y}, {0.5, ymax}, {0, ymax}});
    world.obstacles.emplace_back(std::vector<Point>{{0.5 + gap, 0.5 + (gap / 2.0)},
                                                    {1.0, 0.5 + (gap / 2.0)},
                                                    {1.0, 0.5 + gap},
                                                    {0.5 + gap, 0.5 + gap}});
    basePose = Eigen::Affine2d::Identity();
    basePose.translation()(1) = robot_y;
    goalPose = Eigen::Affine2d::Identity();
    goalPose.translation()(0) = 0.75;
    goalPose.translation()(1) = 0.5 + 1.5 * gap;
    return world;
}

// PlanarManipulator: FK and FABRIK of demos/PlanarManipulator/PlanarManipulator.cpp
// (equal links, every joint bounded).
struct PlanarManipulator {
    unsigned int numLinks_;
    std::vector<double> linkLengths_;
    Eigen::Affine2d baseFrame_;
    std::vector<double> lowerBounds_, upperBounds_;

    PlanarManipulator(unsigned int n, double linkLength, const Eigen::Affine2d &base, double lo, double hi)
        : numLinks_(n), linkLengths_(n, linkLength), baseFrame_(base), lowerBounds_(n, lo), upperBounds_(n, hi) {}

    void FK(const double *joints, std::vector<Eigen::Affine2d> &frames) const {
        frames.clear();
        Eigen::Affine2d frame(baseFrame_);
        for (unsigned int i = 0; i < numLinks_; ++i) {
            Eigen::Affine2d offset(Eigen::Rotation2Dd(joints[i]) * Eigen::Translation2d(linkLengths_[i], 0));
            frame = frame * offset;
            frames.push_back(frame);
        }
    }
    void FK(const double *joints, Eigen::Affine2d &eeFrame) const {
        eeFrame = baseFrame_;
        for (unsigned int i = 0; i < numLinks_; ++i) {
            Eigen::Affine2d offset(Eigen::Rotation2Dd(joints[i]) * Eigen::Translation2d(linkLengths_[i], 0));
            eeFrame = eeFrame * offset;
        }
    }

    bool infeasible(const Eigen::Affine2d &frame) const {
        Eigen::Vector2d loc(-linkLengths_[numLinks_ - 1], 0);
        loc = frame * loc;
        double len = 0.0;
        for (size_t i = 0; i < numLinks_ - 1; ++i) len += linkLengths_[i];
        Eigen::Vector2d org(baseFrame_.translation());
        return (org - loc).norm() > len;
    }

    bool FABRIK(std::vector<double> &solution, const std::vector<double> &seed, const Eigen::Affine2d &desiredFrame,
                double xyTol = 1e-5, double thetaTol = 1e-3) const {
        unsigned int numLinks = numLinks_;
        if (infeasible(desiredFrame)) return false;
        solution.assign(seed.begin(), seed.end());
        Eigen::Vector2d loc(-linkLengths_.back(), 0);
        loc = desiredFrame * loc;
        double v = desiredFrame.matrix()(0, 0);
        if (v < -1.0) v = -1.0;
        if (v > 1.0) v = 1.0;
        double eeTheta = acos(v);
        if (desiredFrame.matrix()(1, 0) < 0) eeTheta = -eeTheta;
        std::vector<Eigen::Vector2d> jointPositions;
        jointPositions.push_back(baseFrame_.translation());
        Eigen::Affine2d frame(baseFrame_);
        for (unsigned int i = 0; i < seed.size(); ++i) {
            Eigen::Affine2d offset(Eigen::Rotation2Dd(seed[i]) * Eigen::Translation2d(linkLengths_[i], 0));
            frame = frame * offset;
            jointPositions.push_back(frame.translation());
        }
        double xyError = std::numeric_limits<double>::max();
        double thetaError = std::numeric_limits<double>::max();
        int numIterations = 0;
        int maxIter = 250;
        while ((xyError > xyTol || thetaError > thetaTol) && numIterations++ < maxIter) {
            xyError = thetaError = 0.0;
            jointPositions[numLinks] = desiredFrame.translation();
            jointPositions[numLinks - 1] = loc;
            Eigen::Affine2d backwardFrame(Eigen::Translation2d(jointPositions[numLinks - 1]) *
                                          Eigen::Rotation2Dd(PI + eeTheta));
            for (int i = jointPositions.size() - 3; i >= 0; --i) {
                double t = linkLengths_[i] / (jointPositions[i + 1] - jointPositions[i]).norm();
                jointPositions[i] = (1 - t) * jointPositions[i + 1] + t * jointPositions[i];
                Eigen::Vector2d vec = backwardFrame.inverse() * jointPositions[i];
                double angle = -atan2(vec(1), vec(0));
                if (angle < lowerBounds_[i] || angle > upperBounds_[i]) {
                    double dlow = fabs(angle - lowerBounds_[i]);
                    double dhigh = fabs(angle - upperBounds_[i]);
                    angle = (dlow < dhigh ? lowerBounds_[i] : upperBounds_[i]);
                }
                Eigen::Affine2d offset(Eigen::Rotation2Dd(-angle) * Eigen::Translation2d(linkLengths_[i], 0));
                backwardFrame = backwardFrame * offset;
                jointPositions[i] = backwardFrame.translation();
            }
            jointPositions[0] = baseFrame_.translation();
            Eigen::Affine2d forwardFrame(baseFrame_);
            for (size_t i = 0; i < jointPositions.size() - 1; ++i) {
                double t = linkLengths_[i] / (jointPositions[i + 1] - jointPositions[i]).norm();
                jointPositions[i + 1] = (1 - t) * jointPositions[i] + t * jointPositions[i + 1];
                Eigen::Vector2d vec = forwardFrame.inverse() * jointPositions[i + 1];
                double angle = atan2(vec(1), vec(0));
                if (angle < lowerBounds_[i] || angle > upperBounds_[i]) {
                    double dlow = fabs(angle - lowerBounds_[i]);
                    double dhigh = fabs(angle - upperBounds_[i]);
                    angle = (dlow < dhigh ? lowerBounds_[i] : upperBounds_[i]);
                }
                solution[i] = angle;
                Eigen::Affine2d offset(Eigen::Rotation2Dd(angle) * Eigen::Translation2d(linkLengths_[i], 0));
                forwardFrame = forwardFrame * offset;
                jointPositions[i + 1] = forwardFrame.translation();
            }
            xyError = (jointPositions.back() - desiredFrame.translation()).norm();
            v = forwardFrame.matrix()(0, 0);
            if (v > 1.0) v = 1.0;
            if (v < -1.0) v = -1.0;
            double thetaActual = acos(v);
            if (forwardFrame.matrix()(1, 0) < 0) thetaActual = -thetaActual;
            thetaError = fabs(eeTheta - thetaActual);
        }
        return xyError < xyTol && thetaError < thetaTol;
    }
};

// PlanarManipulatorIKGoal: goal samples from FABRIK, position only.
class PlanarManipulatorIKGoal : public ob::GoalLazySamples {
public:
    PlanarManipulatorIKGoal(const ob::SpaceInformationPtr &si, const Eigen::Affine2d &goalPose,
                            const PlanarManipulator *manipulator)
        : ob::GoalLazySamples(
              si, [this](const ob::GoalLazySamples *, ob::State *st) { return sampleGoalThread(st); }, false),
          goalPose_(goalPose),
          manipulator_(manipulator) {}

    double distanceGoal(const ob::State *st) const override {
        const double *angles = st->as<ob::RealVectorStateSpace::StateType>()->values;
        Eigen::Affine2d eeFrame;
        manipulator_->FK(angles, eeFrame);
        return (eeFrame.translation() - goalPose_.translation()).norm();  // orientation does not matter
    }

protected:
    bool sampleGoalThread(ob::State *st) const {
        std::vector<double> seed(manipulator_->numLinks_);
        std::vector<double> soln(manipulator_->numLinks_);
        bool good = false;
        unsigned int maxTries = 1000;
        unsigned int tries = 0;
        do {
            for (size_t i = 0; i < seed.size(); ++i) seed[i] = rng_.uniformReal(-PI, PI);
            for (size_t i = 0; i < 10 && !good; ++i) {
                Eigen::Affine2d pose(goalPose_);
                pose.rotate(rng_.uniformReal(-PI, PI));
                if (manipulator_->FABRIK(soln, seed, pose)) {
                    for (size_t k = 0; k < soln.size(); ++k)
                        st->as<ob::RealVectorStateSpace::StateType>()->values[k] = soln[k];
                    good = true;
                }
                tries++;
            }
        } while (!good && tries < maxTries);
        return good;
    }

    Eigen::Affine2d goalPose_;
    const PlanarManipulator *manipulator_;
    mutable ompl::RNG rng_;
};

// PlanarManipulatorStateValidityChecker.h
bool inBetween(Point p0, Point p1, Point p2) {
    bool goodx;
    if (cmpDouble(p1.first, p0.first))
        goodx = cmpDouble(p2.first, p0.first);
    else if (p0.first > p1.first)
        goodx = (p2.first <= p0.first && p2.first >= p1.first);
    else
        goodx = (p2.first >= p0.first && p2.first <= p1.first);
    bool goody;
    if (cmpDouble(p1.second, p0.second))
        goody = cmpDouble(p2.second, p0.second);
    else if (p0.second > p1.second)
        goody = (p2.second <= p0.second && p2.second >= p1.second);
    else
        goody = (p2.second >= p0.second && p2.second <= p1.second);
    return goodx && goody && !equalPoints(p0, p2) && !equalPoints(p1, p2);
}

bool collinearPts(Point p0, Point p1, Point p2) {
    if (fabs(p1.first - p0.first) < 1e-6) {
        bool samex = fabs(p2.first - p1.first) < 1e-6;
        bool goody;
        if (p0.second > p1.second)
            goody = (p2.second <= p0.second && p2.second >= p1.second);
        else
            goody = (p2.second >= p0.second && p2.second <= p1.second);
        return samex && goody;
    }
    const double m = (p1.second - p0.second) / (p1.first - p0.first);
    const double b = p0.second - p0.first * m;
    const double y = m * p2.first + b;
    return fabs(y - p2.second) < 1e-6;
}

bool lineLineIntersection(Point p1, Point p2, Point p3, Point p4) {
    if (collinearPts(p3, p4, p1) && inBetween(p3, p4, p1)) return true;
    if (collinearPts(p3, p4, p2) && inBetween(p3, p4, p2)) return true;
    if (collinearPts(p1, p2, p3) && inBetween(p1, p2, p3)) return true;
    if (collinearPts(p1, p2, p4) && inBetween(p1, p2, p4)) return true;
    double x1 = p1.first, x2 = p2.first, x3 = p3.first, x4 = p4.first;
    double y1 = p1.second, y2 = p2.second, y3 = p3.second, y4 = p4.second;
    double check = (x1 - x2) * (y3 - y4) - (y1 - y2) * (x3 - x4);
    if (fabs(check) < 1e-6) return false;
    double x = ((x1 * y2 - y1 * x2) * (x3 - x4) - (x1 - x2) * (x3 * y4 - y3 * x4)) /
               ((x1 - x2) * (y3 - y4) - (y1 - y2) * (x3 - x4));
    double y = ((x1 * y2 - y1 * x2) * (y3 - y4) - (y1 - y2) * (x3 * y4 - y3 * x4)) /
               ((x1 - x2) * (y3 - y4) - (y1 - y2) * (x3 - x4));
    Point candidate(x, y);
    return inBetween(p1, p2, candidate) && inBetween(p3, p4, candidate);
}

class PlanarManipulatorCollisionChecker : public ob::StateValidityChecker {
public:
    PlanarManipulatorCollisionChecker(const ob::SpaceInformationPtr &si, const PlanarManipulator &manip,
                                      const PolyWorld &world, bool selfCollision)
        : ob::StateValidityChecker(si), manip_(manip), world_(world), selfCollision_(selfCollision) {}

    bool isValid(const ob::State *state) const override {
        g_checks.fetch_add(1, std::memory_order_relaxed);
        const double *angles = state->as<ob::RealVectorStateSpace::StateType>()->values;
        std::vector<Eigen::Affine2d> frames;
        manip_.FK(angles, frames);
        std::vector<Point> coordinates;
        const Eigen::Affine2d &baseFrame = manip_.baseFrame_;
        coordinates.push_back({baseFrame.translation()[0], baseFrame.translation()[1]});
        for (size_t i = 0; i < frames.size(); ++i)
            coordinates.push_back({frames[i].translation()(0), frames[i].translation()(1)});
        for (size_t i = 1; i < coordinates.size(); ++i)
            if (world_.outOfBounds(coordinates[i])) return false;
        for (size_t i = 1; i < coordinates.size(); ++i)
            for (size_t j = 0; j < world_.obstacles.size(); ++j)
                if (world_.obstacles[j].inside(coordinates[i])) return false;
        if (selfCollision_ && inSelfCollision(coordinates)) return false;
        for (size_t i = 0; i < coordinates.size() - 1; ++i) {
            Point p1 = coordinates[i];
            Point p2 = coordinates[i + 1];
            for (size_t j = 0; j < world_.obstacles.size(); ++j) {
                const ConvexPolygon &obstacle = world_.obstacles[j];
                Point prev = obstacle[obstacle.numPoints() - 1];
                for (size_t k = 0; k < obstacle.numPoints(); ++k) {
                    if (lineLineIntersection(p1, p2, prev, obstacle[k])) return false;
                    prev = obstacle[k];
                }
            }
        }
        return true;
    }

private:
    bool inSelfCollision(const std::vector<Point> &points) const {
        if (points.size() < 3) return false;
        for (size_t i = 0; i < points.size() - 1; ++i)
            for (size_t j = i + 1; j < points.size() - 1; ++j)
                if (lineLineIntersection(points[i], points[i + 1], points[j], points[j + 1])) return true;
        return false;
    }

    const PlanarManipulator &manip_;
    const PolyWorld &world_;
    bool selfCollision_;
};

// ---------------------------------------------------------------------------
// The runs
// ---------------------------------------------------------------------------

ob::PlannerPtr makePlanner(const std::string &name, const ob::SpaceInformationPtr &si) {
    if (name == "kpiece") return std::make_shared<og::KPIECE1>(si);
    if (name == "stride") return std::make_shared<og::STRIDE>(si);
    if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
    return nullptr;
}

// Every motion of the path checked at 100 times OMPL's resolution.
bool denseValid(const og::SimpleSetup &ss, const og::PathGeometric &path) {
    const auto &si = ss.getSpaceInformation();
    const auto &space = si->getStateSpace();
    ob::State *s = si->allocState();
    bool ok = true;
    for (std::size_t i = 0; ok && i + 1 < path.getStateCount(); ++i) {
        const ob::State *a = path.getState(i);
        const ob::State *b = path.getState(i + 1);
        unsigned int steps = 100 * std::max(1u, space->validSegmentCount(a, b));
        for (unsigned int k = 0; ok && k <= steps; ++k) {
            space->interpolate(a, b, (double)k / steps, s);
            ok = si->isValid(s);
        }
    }
    si->freeState(s);
    return ok;
}

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

int usage() {
    std::fprintf(stderr,
                 "usage: ompl_chain horn|corridor|constricted N self|walls kpiece|stride|rrtconnect RUNS "
                 "TIMEOUT_S SEED [PATHS]\n");
    return 2;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 8 && argc != 9) return usage();
    const std::string problem = argv[1];
    char *end = nullptr;
    const long n = std::strtol(argv[2], &end, 10);
    if (*end != '\0' || n < 3 || n > 1000) return usage();
    const std::string collision = argv[3];
    if (collision != "self" && collision != "walls") return usage();
    const bool selfCollision = collision == "self";
    const std::string plannerName = argv[4];
    const long runs = std::strtol(argv[5], &end, 10);
    if (*end != '\0' || runs < 1) return usage();
    const double timeout = std::strtod(argv[6], &end);
    if (*end != '\0' || !(timeout > 0)) return usage();
    const unsigned long seed = std::strtoul(argv[7], &end, 10);
    if (*end != '\0') return usage();
    std::ofstream paths;
    if (argc == 9) {
        paths.open(argv[8]);
        if (!paths) {
            std::fprintf(stderr, "ompl_chain: cannot write %s\n", argv[8]);
            return 2;
        }
        paths << "run,state";
        for (long i = 1; i <= n; ++i) paths << ",q" << i << "_deg";
        paths << "\n";
        paths.precision(17);
    }

    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(seed);

    const unsigned int numLinks = n;
    Environment env;
    std::unique_ptr<PolyWorld> world;
    std::unique_ptr<PlanarManipulator> manipulator;
    Eigen::Affine2d goalFrame;
    std::shared_ptr<og::SimpleSetup> ss;

    if (problem == "horn") {
        // KinematicChainBenchmark.cpp
        env = createHornEnvironment(numLinks, log((double)numLinks) / (double)numLinks);
        auto chain = std::make_shared<KinematicChainSpace>(numLinks, 1. / (double)numLinks, &env);
        ss = std::make_shared<og::SimpleSetup>(chain);
        ss->setStateValidityChecker(
            std::make_shared<KinematicChainValidityChecker>(ss->getSpaceInformation(), selfCollision));
        ob::ScopedState<> start(chain), goal(chain);
        std::vector<double> startVec(numLinks, PI / (double)numLinks);
        std::vector<double> goalVec(numLinks, 0);
        startVec[0] = 0.;
        goalVec[0] = PI - .001;
        chain->setup();
        chain->copyFromReals(start.get(), startVec);
        chain->copyFromReals(goal.get(), goalVec);
        ss->setStartAndGoalStates(start, goal);
    } else if (problem == "corridor" || problem == "constricted") {
        // PlanarManipulatorDemo.cpp: CreateProblem, setupOMPL
        Eigen::Affine2d baseFrame;
        world = std::make_unique<PolyWorld>(problem == "corridor"
                                                ? createCorridorProblem(numLinks, baseFrame, goalFrame)
                                                : createConstrictedProblem(numLinks, baseFrame, goalFrame));
        manipulator = std::make_unique<PlanarManipulator>(numLinks, 1.0 / numLinks, baseFrame, -PI, PI);
        auto space = std::make_shared<ob::RealVectorStateSpace>(numLinks);
        ob::RealVectorBounds bounds(numLinks);
        bounds.setLow(-PI);
        bounds.setHigh(PI);
        space->setBounds(bounds);
        ss = std::make_shared<og::SimpleSetup>(space);
        ss->setStateValidityChecker(std::make_shared<PlanarManipulatorCollisionChecker>(
            ss->getSpaceInformation(), *manipulator, *world, selfCollision));
        ss->getSpaceInformation()->setStateValidityCheckingResolution(0.001);
        ob::State *start = space->allocState();
        double *start_angles = start->as<ob::RealVectorStateSpace::StateType>()->values;
        for (size_t i = 0; i < numLinks; ++i) start_angles[i] = 1e-7;
        ss->getProblemDefinition()->addStartState(start);
        space->freeState(start);
    } else {
        return usage();
    }

    // OMPL_CHAIN_RESOLUTION: the motion resolution (a fraction of the
    // space's extent) in place of the problem's, for runs at a finer one.
    if (const char *resolution = std::getenv("OMPL_CHAIN_RESOLUTION")) {
        const double r = std::strtod(resolution, &end);
        if (*end != '\0' || !(r > 0 && r < 1)) return usage();
        ss->getSpaceInformation()->setStateValidityCheckingResolution(r);
    }
    if (!makePlanner(plannerName, ss->getSpaceInformation())) return usage();
    const bool lazyGoal = problem != "horn";

    // The watchdog: a solve still running 10 s past its budget does not
    // check its termination condition any more (RRTConnect on the horn
    // with self-collision, now and then, in a nearest-neighbour query on a
    // state of garbage values): report the run as hung and end the process.
    std::atomic<bool> solving(false);
    std::atomic<long> current(0);
    std::thread([&solving, &current, timeout] {
        long watched = -1;
        auto since = std::chrono::steady_clock::now();
        for (;;) {
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            const auto now = std::chrono::steady_clock::now();
            if (!solving.load() || current.load() != watched) {
                watched = solving.load() ? current.load() : -1;
                since = now;
            } else if (seconds(now - since) > timeout + 10.0) {
                std::printf("run %ld hung %.6f 0 0 - 0 0\n", watched, seconds(now - since));
                std::fflush(stdout);
                std::_Exit(3);
            }
        }
    }).detach();

    for (long run = 0; run < runs; ++run) {
        current.store(run);
        std::shared_ptr<PlanarManipulatorIKGoal> goal;
        if (lazyGoal) {
            goal = std::make_shared<PlanarManipulatorIKGoal>(ss->getSpaceInformation(), goalFrame, manipulator.get());
            goal->setThreshold(1e-3);
            ss->setGoal(goal);
        }
        // A fresh planner per run (Benchmark clears one planner between
        // runs instead): no state carried over from an earlier run. (It
        // was tried against the hang the watchdog catches; that happens
        // with fresh planners too.)
        ss->setPlanner(makePlanner(plannerName, ss->getSpaceInformation()));
        ss->setup();
        ss->getProblemDefinition()->clearSolutionPaths();
        if (goal) goal->startSampling();

        g_checks.store(0);
        const auto t0 = std::chrono::steady_clock::now();
        solving.store(true);
        ob::PlannerStatus status = ss->solve(ob::timedPlannerTerminationCondition(timeout));
        solving.store(false);
        const auto t1 = std::chrono::steady_clock::now();
        if (goal) goal->stopSampling();
        (void)status;

        // The search's work: its tree's vertices and the states it checked.
        const long checks = g_checks.load();
        ob::PlannerData data(ss->getSpaceInformation());
        ss->getPlanner()->getPlannerData(data);
        const unsigned int vertices = data.numVertices();
        const bool exact = ss->haveExactSolutionPath();
        const char *label = exact ? "exact" : (ss->haveSolutionPath() ? "approximate" : "none");
        double simplify = 0.0;
        std::size_t states = 0;
        const char *dense = "-";
        if (exact) {
            const auto s0 = std::chrono::steady_clock::now();
            ss->simplifySolution();
            const auto s1 = std::chrono::steady_clock::now();
            simplify = seconds(s1 - s0);
            const og::PathGeometric &path = ss->getSolutionPath();
            states = path.getStateCount();
            dense = denseValid(*ss, path) ? "ok" : "bad";
            if (paths) {
                // On the horn a motion turns each joint the short way round
                // (KinematicChainSpace::interpolate): unwrap, so that straight
                // joint-space motions between the rows are OMPL's motions.
                std::vector<double> q(numLinks), previous(numLinks);
                for (std::size_t i = 0; i < states; ++i) {
                    const double *v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>()->values;
                    for (unsigned int j = 0; j < numLinks; ++j) {
                        q[j] = v[j];
                        if (i > 0 && !lazyGoal) q[j] = previous[j] + std::remainder(v[j] - previous[j], 2.0 * PI);
                    }
                    paths << run << "," << i;
                    for (unsigned int j = 0; j < numLinks; ++j) paths << "," << q[j] * 180.0 / PI;
                    paths << "\n";
                    previous = q;
                }
            }
        }
        std::printf("run %ld %s %.6f %.6f %zu %s %u %ld\n", run, label, seconds(t1 - t0), simplify, states, dense,
                    vertices, checks);
        std::fflush(stdout);
    }
    return 0;
}
