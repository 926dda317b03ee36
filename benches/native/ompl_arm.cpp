// Native OMPL on a planfig arm scene: OMPL's own RRTConnect or RRT (C++) in the same joint
// space (limits), with a state validity checker of the same capsule model as planfig's
// ArmSpace, and OMPL's DiscreteMotionValidator at a documented resolution. Prints one line
// per run and a summary: solved runs, median plan time (solve() only), median length of the
// raw path (joint space, L2, as planfig's raw path length). The goal is planfig's: a state
// within the goal tolerance from which the straight motion to the goal is valid, the path
// ending at the goal; the range is the scene's step; every other setting is OMPL's default
// (RRT's goal bias 0.05, as planfig's arm scenes).
//
//   cargo bench --bench native_arms      (writes the scene text and runs this, side by side)
//   ./ompl_arm connect|rrt RUNS RESOLUTION_RAD [SEED] [MAX_SECONDS] [paced] < arm.txt
//
// `paced` (how the bench runs it): the scene text ends at a line `end`, and each run waits for
// a line `go` on standard input and prints its line at once, so that the bench can take turns
// with planfig's runs of the same query (a drift in the machine's speed then falls on both).
//
// The scene text (planfig::export::native_arm writes it) has the lines
//   arm JOINTS AXES / lo q.. / hi q.. / start q.. / goal q.. / wlo x y z / whi x y z /
//   step s / goal_tolerance t / clearance c /
//   base R00 R01 R02 t0 R10 R11 R12 t1 R20 R21 R22 t2   (the world frame of body 0)
//   joint revolute|prismatic <12 numbers> ux uy uz   (one per joint: its origin in the frame
//       of the body before it, then a turn by q about, or a slide by q along, the unit axis
//       u; joint k moves body k + 1)
//   capsule BODY RADIUS ax ay az bx by bz   (a segment in body BODY's frame, grown by RADIUS)
//   pair I J                                (capsules I and J are checked against each other)
//   sphere r c.. / box min.. max.. / obox c.. half.. R.. / cylinder r half_length c.. R..
// A state is valid when it is within the joint limits, every capsule's end points are at
// least its radius inside the workspace bounds on the first AXES axes, every capsule is
// farther than its radius from every obstacle grown by the clearance (balls by the
// clearance, boxes and cylinders by it along every axis, as planfig inflates them), and
// every listed pair is farther apart than the sum of their radii.
//
// Not part of CI: a developer's measurement.
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

using V = std::array<double, 3>;
static V add(V a, V b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
static V sub(V a, V b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
static V mul(V a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
static double dot(V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm(V a) { return std::sqrt(dot(a, a)); }

// A rigid transform: x -> R x + t.
struct Tf {
    double R[3][3]{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    V t{};
    V apply(V x) const {
        V y = t;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) y[i] += R[i][j] * x[j];
        return y;
    }
    Tf then(const Tf &o) const {  // this * o
        Tf r;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                r.R[i][j] = 0;
                for (int k = 0; k < 3; ++k) r.R[i][j] += R[i][k] * o.R[k][j];
            }
        }
        r.t = apply(o.t);
        return r;
    }
};

// Rotation by q about the unit axis u (Rodrigues).
static Tf rotation(V u, double q) {
    Tf r;
    const double c = std::cos(q), s = std::sin(q), k = 1 - c;
    const double x = u[0], y = u[1], z = u[2];
    double m[3][3] = {{c + x * x * k, x * y * k - z * s, x * z * k + y * s},
                      {y * x * k + z * s, c + y * y * k, y * z * k - x * s},
                      {z * x * k - y * s, z * y * k + x * s, c + z * z * k}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r.R[i][j] = m[i][j];
    return r;
}

// Distance from p to the segment a-b.
static double seg_point(V a, V b, V p) {
    V d = sub(b, a);
    double dd = dot(d, d), t = 0;
    if (dd > 0) t = std::clamp(dot(sub(p, a), d) / dd, 0.0, 1.0);
    return norm(sub(add(a, mul(d, t)), p));
}

// Ericson 5.1.9: the distance between two segments.
static double seg_seg(V p1, V q1, V p2, V q2) {
    V d1 = sub(q1, p1), d2 = sub(q2, p2), r = sub(p1, p2);
    double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r), s = 0, t = 0;
    if (a == 0 && e == 0) {
    } else if (a == 0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        double c = dot(d1, r);
        if (e == 0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            double b = dot(d1, d2), den = a * e - b * b;
            s = den > 0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) { t = 0; s = std::clamp(-c / a, 0.0, 1.0); }
            else if (t > 1) { t = 1; s = std::clamp((b - c) / a, 0.0, 1.0); }
        }
    }
    return norm(sub(add(p1, mul(d1, s)), add(p2, mul(d2, t))));
}

// Segment-box distance, as planfig's: the squared distance is a quadratic in t between the
// parameters where the segment crosses a slab plane, each piece minimised in closed form.
static double seg_box(V a, V b, V lo, V hi) {
    V d = sub(b, a);
    double ts[8] = {0, 1};
    int n = 2;
    for (int i = 0; i < 3; ++i)
        if (d[i] != 0)
            for (double bound : {lo[i], hi[i]}) {
                double t = (bound - a[i]) / d[i];
                if (t > 0 && t < 1) ts[n++] = t;
            }
    std::sort(ts, ts + n);
    double best = INFINITY;
    for (int k = 0; k + 1 < n; ++k) {
        double t0 = ts[k], t1 = ts[k + 1], tm = 0.5 * (t0 + t1), qa = 0, qb = 0, qc = 0;
        for (int i = 0; i < 3; ++i) {
            double x = a[i] + tm * d[i], c;
            if (x < lo[i]) c = lo[i];
            else if (x > hi[i]) c = hi[i];
            else continue;
            double e = a[i] - c;
            qa += d[i] * d[i];
            qb += 2 * d[i] * e;
            qc += e * e;
        }
        auto f = [&](double t) { return (qa * t + qb) * t + qc; };
        double m = std::min(f(t0), f(t1));
        if (qa > 0) m = std::min(m, f(std::clamp(-qb / (2 * qa), t0, t1)));
        best = std::min(best, std::max(m, 0.0));
    }
    return std::sqrt(best);
}

// A frame: centre and rotation (columns = local axes); local(p) = R^T (p - c).
struct Frame {
    V c{};
    double R[3][3]{};
    V local(V p) const {
        V l{};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) l[i] += R[j][i] * (p[j] - c[j]);
        return l;
    }
};

// Distance from the segment la + t d (local coordinates) to the capped cylinder about z, as
// planfig's: g(t), the distance from the segment's point to the cylinder, is convex, so the
// tangents at two points whose slopes differ in sign meet below the minimum; cutting planes
// there (alternating with bisection) close the gap to 1e-10 relative.
static double seg_cylinder(V la, V lb, double r, double hl) {
    V d = sub(lb, la);
    auto vs = [&](double t, double &slope) {
        V q = add(la, mul(d, t));
        double rho = std::hypot(q[0], q[1]);
        double keep = rho > r ? 1 - r / rho : 0;
        V off{q[0] * keep, q[1] * keep, q[2] > hl ? q[2] - hl : (q[2] < -hl ? q[2] + hl : 0)};
        double g = norm(off);
        slope = g > 0 ? dot(off, d) / g : 0;
        return g;
    };
    double l = 0, sl = 0, gl = vs(0, sl);
    if (!(sl < 0)) return gl;
    double rr = 1, sr = 0, gr = vs(1, sr);
    if (!(sr > 0)) return gr;
    double upper = std::min(gl, gr), lower = 0;
    for (int k = 0; k < 100; ++k) {
        double t = (gr - gl + sl * l - sr * rr) / (sl - sr);
        lower = std::min(gl + sl * (t - l), upper);
        if (upper - lower <= 1e-10 * upper) break;
        if (k % 2 == 1 || !(t > l && t < rr)) t = 0.5 * (l + rr);
        double s = 0, g = vs(t, s);
        upper = std::min(upper, g);
        if (s < 0) { l = t; gl = g; sl = s; }
        else if (s > 0) { rr = t; gr = g; sr = s; }
        else return g;
    }
    return std::max(lower, 0.0);
}

struct Obstacle {
    enum Kind { Ball, Box, OBox, Cyl } kind;
    V a{}, b{};  // ball: centre, (r); box: min, max; obox: half extents in b; cyl: (r, hl) in b
    double r = 0;
    Frame f;
    double distance(V p, V q) const {
        switch (kind) {
            case Ball: return std::max(seg_point(p, q, a) - r, 0.0);
            case Box: return seg_box(p, q, a, b);
            case OBox: return seg_box(f.local(p), f.local(q), mul(b, -1), b);
            case Cyl: return seg_cylinder(f.local(p), f.local(q), b[0], b[1]);
        }
        return 0;
    }
};

struct Arm {
    int n = 0, axes = 3;
    std::vector<double> lo, hi, start, goal;
    V wlo{}, whi{};
    double step = 0, tol = 0, clearance = 0;
    Tf base;
    std::vector<Tf> fixed;
    std::vector<V> axis;
    std::vector<bool> prismatic;
    struct Capsule { int body; double r; V a, b; };
    std::vector<Capsule> capsules;
    std::vector<std::pair<int, int>> pairs;
    std::vector<Obstacle> obstacles;

    bool valid(const double *q) const {
        for (int i = 0; i < n; ++i)
            if (!(q[i] >= lo[i] && q[i] <= hi[i])) return false;
        std::array<Tf, 17> body;
        Tf t = base;
        body[0] = t;
        for (int i = 0; i < n; ++i) {
            t = t.then(fixed[i]);
            if (prismatic[i]) {
                Tf s;
                s.t = mul(axis[i], q[i]);
                t = t.then(s);
            } else {
                t = t.then(rotation(axis[i], q[i]));
            }
            body[i + 1] = t;
        }
        std::array<std::pair<V, V>, 64> w;
        for (size_t k = 0; k < capsules.size(); ++k) {
            const auto &c = capsules[k];
            V p = body[c.body].apply(c.a), e = body[c.body].apply(c.b);
            for (int i = 0; i < axes; ++i)
                for (V x : {p, e})
                    if (!(std::min(x[i] - wlo[i], whi[i] - x[i]) - c.r >= 0)) return false;
            for (const auto &o : obstacles)
                if (!(o.distance(p, e) - c.r > 0)) return false;
            w[k] = {p, e};
        }
        for (auto [i, j] : pairs)
            if (!(seg_seg(w[i].first, w[i].second, w[j].first, w[j].second) - capsules[i].r -
                      capsules[j].r >
                  0))
                return false;
        return true;
    }
};

// planfig's goal test: a state within the goal tolerance whose straight motion to the goal
// is valid (the path then ends with that motion, at the goal itself). OMPL's own GoalState
// would accept the state alone, a path that ends up to the tolerance short of the goal.
class ConnectingGoal : public ob::GoalState {
public:
    explicit ConnectingGoal(const ob::SpaceInformationPtr &si) : ob::GoalState(si) {}
    bool isSatisfied(const ob::State *st, double *distance) const override {
        const double d = distanceGoal(st);
        if (distance != nullptr) *distance = d;
        return d <= threshold_ && si_->checkMotion(st, state_);
    }
};

static std::string bad_line;

static Arm read_arm(std::istream &in) {
    Arm a;
    std::string line;
    auto vec = [](std::istringstream &ss, int n) {
        std::vector<double> v(n);
        for (auto &x : v) ss >> x;
        return v;
    };
    auto v3 = [](std::istringstream &ss) { V v{}; ss >> v[0] >> v[1] >> v[2]; return v; };
    auto rot = [](std::istringstream &ss, double R[3][3]) {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) ss >> R[i][j];
    };
    while (std::getline(in, line)) {
        std::istringstream ss(line);
        std::string key;
        ss >> key;
        if (key == "end") break;
        if (key == "arm") ss >> a.n >> a.axes;
        else if (key == "lo") a.lo = vec(ss, a.n);
        else if (key == "hi") a.hi = vec(ss, a.n);
        else if (key == "start") a.start = vec(ss, a.n);
        else if (key == "goal") a.goal = vec(ss, a.n);
        else if (key == "wlo") a.wlo = v3(ss);
        else if (key == "whi") a.whi = v3(ss);
        else if (key == "step") ss >> a.step;
        else if (key == "goal_tolerance") ss >> a.tol;
        else if (key == "clearance") ss >> a.clearance;
        else if (key == "base" || key == "joint") {
            std::string kind;
            if (key == "joint") ss >> kind;
            Tf t;
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) ss >> t.R[i][j];
                ss >> t.t[i];
            }
            if (key == "base") {
                a.base = t;
            } else {
                a.fixed.push_back(t);
                a.axis.push_back(v3(ss));
                a.prismatic.push_back(kind == "prismatic");
                if (kind != "prismatic" && kind != "revolute") bad_line = line;
            }
        } else if (key == "capsule") {
            Arm::Capsule c{};
            ss >> c.body >> c.r;
            c.a = v3(ss);
            c.b = v3(ss);
            a.capsules.push_back(c);
        } else if (key == "pair") {
            int i = 0, j = 0;
            ss >> i >> j;
            a.pairs.emplace_back(i, j);
        } else if (key == "sphere") {
            Obstacle o{Obstacle::Ball};
            ss >> o.r;
            o.a = v3(ss);
            o.r += a.clearance;
            a.obstacles.push_back(o);
        } else if (key == "box") {
            Obstacle o{Obstacle::Box};
            o.a = sub(v3(ss), V{a.clearance, a.clearance, a.clearance});
            o.b = add(v3(ss), V{a.clearance, a.clearance, a.clearance});
            a.obstacles.push_back(o);
        } else if (key == "obox") {
            Obstacle o{Obstacle::OBox};
            o.f.c = v3(ss);
            o.b = add(v3(ss), V{a.clearance, a.clearance, a.clearance});
            rot(ss, o.f.R);
            a.obstacles.push_back(o);
        } else if (key == "cylinder") {
            Obstacle o{Obstacle::Cyl};
            ss >> o.b[0] >> o.b[1];
            o.b[0] += a.clearance;
            o.b[1] += a.clearance;
            o.f.c = v3(ss);
            rot(ss, o.f.R);
            a.obstacles.push_back(o);
        } else if (!key.empty()) {
            bad_line = line;
        }
        if (!ss && !key.empty()) bad_line = line;
    }
    return a;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s connect|rrt RUNS RESOLUTION_RAD [SEED] [MAX_SECONDS] [paced] < arm.txt\n",
                     argv[0]);
        return 2;
    }
    const std::string which = argv[1];
    const int runs = std::atoi(argv[2]);
    const double resolution = std::atof(argv[3]);
    ompl::RNG::setSeed(argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 1);
    const double max_seconds = argc > 5 ? std::atof(argv[5]) : 10.0;
    const bool paced = argc > 6 && std::string(argv[6]) == "paced";
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const Arm arm = read_arm(std::cin);
    if (!bad_line.empty()) {
        std::fprintf(stderr, "ompl_arm: cannot read the scene line \"%s\"\n", bad_line.c_str());
        return 2;
    }
    std::string why;
    if (arm.n < 1 || arm.n > 16) why = "the arm needs 1 to 16 joints";
    else if (int(arm.fixed.size()) != arm.n) why = "one joint line per joint";
    else if (int(arm.lo.size()) != arm.n || int(arm.hi.size()) != arm.n) why = "lo and hi need a value per joint";
    else if (arm.capsules.size() > 64) why = "at most 64 capsules";
    else if (!(arm.step > 0)) why = "the step must be positive";
    else if (runs <= 0 || !(resolution > 0)) why = "RUNS and RESOLUTION_RAD must be positive";
    else if (which != "connect" && which != "rrt") why = "the planner is connect or rrt";
    for (const auto &c : arm.capsules)
        if (why.empty() && (c.body < 0 || c.body > arm.n)) why = "a capsule's body is out of range";
    for (auto [i, j] : arm.pairs)
        if (why.empty() && (i < 0 || j < 0 || i >= int(arm.capsules.size()) || j >= int(arm.capsules.size())))
            why = "a pair names a capsule that is not there";
    if (!why.empty()) {
        std::fprintf(stderr, "ompl_arm: no usable arm scene on standard input or bad arguments: %s\n", why.c_str());
        return 2;
    }

    auto space = std::make_shared<ob::RealVectorStateSpace>(arm.n);
    ob::RealVectorBounds bounds(arm.n);
    for (int i = 0; i < arm.n; ++i) { bounds.setLow(i, arm.lo[i]); bounds.setHigh(i, arm.hi[i]); }
    space->setBounds(bounds);
    // The discrete motion check tests states at most `resolution` rad apart (L2).
    space->setLongestValidSegmentFraction(resolution / space->getMaximumExtent());
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([&](const ob::State *s) {
        return arm.valid(s->as<ob::RealVectorStateSpace::StateType>()->values);
    });
    si->setup();
    {
        ob::ScopedState<> s(space), g(space);
        for (int i = 0; i < arm.n; ++i) { s[i] = arm.start[i]; g[i] = arm.goal[i]; }
        if (!si->isValid(s.get()) || !si->isValid(g.get())) {
            std::fprintf(stderr, "ompl_arm: the start or goal is invalid in the native model\n");
            return 2;
        }
    }

    std::vector<double> times, lengths;
    int solved = 0;
    for (int run = 0; run < runs; ++run) {
        if (paced) {
            std::string go;
            if (!std::getline(std::cin, go) || go != "go") break;
        }
        ob::ScopedState<> start(space), goal(space);
        for (int i = 0; i < arm.n; ++i) { start[i] = arm.start[i]; goal[i] = arm.goal[i]; }
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        pdef->addStartState(start);
        auto g = std::make_shared<ConnectingGoal>(si);
        g->setState(goal);
        g->setThreshold(arm.tol);
        pdef->setGoal(g);
        ob::PlannerPtr planner;
        if (which == "connect") {
            auto p = std::make_shared<og::RRTConnect>(si);
            p->setRange(arm.step);
            planner = p;
        } else {
            auto p = std::make_shared<og::RRT>(si);
            p->setRange(arm.step);
            planner = p;
        }
        planner->setProblemDefinition(pdef);
        planner->setup();
        const auto t0 = std::chrono::steady_clock::now();
        ob::PlannerStatus st = planner->solve(ob::timedPlannerTerminationCondition(max_seconds));
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double len = INFINITY;
        if (st == ob::PlannerStatus::EXACT_SOLUTION) {
            ++solved;
            auto *path = pdef->getSolutionPath()->as<og::PathGeometric>();
            // The last motion, to the goal itself (checked by the goal test).
            if (path->getStateCount() > 0 && si->distance(path->getStates().back(), goal.get()) > 0)
                path->append(goal.get());
            len = path->length();
        }
        times.push_back(secs);
        lengths.push_back(len);
        std::printf("run %d time_s %.6f length %.4f\n", run, secs, len);
        if (paced) std::fflush(stdout);
    }
    std::sort(times.begin(), times.end());
    std::sort(lengths.begin(), lengths.end());
    auto med = [](const std::vector<double> &v) {
        size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    const int done = int(times.size());
    std::printf("summary %s solved %d runs %d median_time_s %.6f median_length %.4f\n",
                which.c_str(), solved, done, done ? med(times) : NAN, done ? med(lengths) : NAN);
    return 0;
}
