// Orocos KDL's Levenberg-Marquardt IK (ChainIkSolverPos_LMA) on a planar
// revolute arm, the usual numeric choice the `planar ik` throughput is
// compared with (issue 14). Built and run by benches/scripts/kdl_compare.py;
// not part of `cargo test`.
//
// Usage: kdl_ik ROBOT TARGETS
//   ROBOT:   "base X Y DEG" then one "revolute LINK LO_DEG HI_DEG" per joint
//   TARGETS: CSV "x,y,phi_deg" with a header line
// Per target: LMA (error norm 1e-8, at most 500 iterations, x, y and the
// rotation about z weighted 1) from the limit midpoints, then from up to RESTARTS
// uniform random joint vectors within the limits (seeded), each result
// reduced modulo 2 pi into the limits where it can be and accepted when it
// is within the limits and its forward kinematics meets the target to 1e-6
// in position and 1e-6 degrees in orientation (the planar ik tolerance).
// Prints: "solved N of M, S targets/s" with the solving loop's wall time.

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr int RESTARTS = 100;

struct Target {
    double x, y, phi;
};

double wrap(double a) {
    a = std::fmod(a + M_PI, 2.0 * M_PI);
    if (a < 0) a += 2.0 * M_PI;
    return a - M_PI;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: kdl_ik ROBOT TARGETS\n");
        return 2;
    }
    std::ifstream robot_file(argv[1]);
    std::string word;
    double bx = 0, by = 0, bdeg = 0;
    std::vector<double> lo, hi;
    KDL::Chain chain;
    while (robot_file >> word) {
        if (word == "base") {
            robot_file >> bx >> by >> bdeg;
            chain.addSegment(KDL::Segment(
                KDL::Joint(KDL::Joint::None),
                KDL::Frame(KDL::Rotation::RotZ(bdeg * M_PI / 180.0), KDL::Vector(bx, by, 0))));
        } else if (word == "revolute") {
            double link, l, h;
            robot_file >> link >> l >> h;
            lo.push_back(l * M_PI / 180.0);
            hi.push_back(h * M_PI / 180.0);
            chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                          KDL::Frame(KDL::Vector(link, 0, 0))));
        } else {
            std::fprintf(stderr, "kdl_ik: unknown joint `%s`\n", word.c_str());
            return 2;
        }
    }
    const unsigned n = chain.getNrOfJoints();
    std::ifstream target_file(argv[2]);
    std::string line;
    std::getline(target_file, line);  // header
    std::vector<Target> targets;
    while (std::getline(target_file, line)) {
        Target t;
        if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &t.x, &t.y, &t.phi) == 3) {
            t.phi *= M_PI / 180.0;
            targets.push_back(t);
        }
    }
    // x, y and the rotation about z count; the rest cannot move.
    Eigen::Matrix<double, 6, 1> weights;
    weights << 1.0, 1.0, 0.0, 0.0, 0.0, 1.0;
    KDL::ChainIkSolverPos_LMA ik(chain, weights, 1e-8, 500, 1e-15);
    KDL::ChainFkSolverPos_recursive fk(chain);
    std::mt19937_64 rng(42);
    std::vector<std::uniform_real_distribution<double>> uniform;
    for (unsigned i = 0; i < n; ++i) uniform.emplace_back(lo[i], hi[i]);
    KDL::JntArray init(n), out(n);
    KDL::Frame end;
    unsigned solved = 0;
    auto start = std::chrono::steady_clock::now();
    for (const Target& t : targets) {
        KDL::Frame goal(KDL::Rotation::RotZ(t.phi), KDL::Vector(t.x, t.y, 0));
        for (unsigned i = 0; i < n; ++i) init(i) = 0.5 * (lo[i] + hi[i]);
        for (int attempt = 0; attempt <= RESTARTS; ++attempt) {
            if (attempt > 0)
                for (unsigned i = 0; i < n; ++i) init(i) = uniform[i](rng);
            ik.CartToJnt(init, goal, out);
            bool within = true;
            for (unsigned i = 0; i < n && within; ++i) {
                double v = lo[i] + std::fmod(std::fmod(out(i) - lo[i], 2 * M_PI) + 2 * M_PI, 2 * M_PI);
                out(i) = v;
                within = v <= hi[i] + 1e-12;
            }
            if (!within) continue;
            fk.JntToCart(out, end);
            double dx = end.p.x() - t.x, dy = end.p.y() - t.y;
            double a, b, c;
            end.M.GetRPY(a, b, c);
            if (std::hypot(dx, dy) <= 1e-6 && std::fabs(wrap(c - t.phi)) <= 1e-6 * M_PI / 180.0) {
                ++solved;
                break;
            }
        }
    }
    double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("solved %u of %zu, %.0f targets/s\n", solved, targets.size(),
                targets.size() / seconds);
    return 0;
}
