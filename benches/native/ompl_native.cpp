// Native OMPL reference for planfig's anytime targets: runs OMPL's own InformedRRTstar (or
// RRTstar) on a planfig scene under a wall-clock budget and prints one solution length per
// run, then the median. Collision checks are exact (segment against sphere and box, and in
// their own frames against rotated boxes and capped cylinders, grown by the same 1e-12
// rounding margin), like planfig's, instead of OMPL's sampled DiscreteMotionValidator, so
// both planners answer the same question. The goal is the exact goal state; the range is the scene's step; goal bias
// and every other setting are OMPL's defaults.
//
//   python3 scene_txt.py ../../scenes/paper-2d.toml | ./ompl_native informed 0.1 25
//
// Not part of CI: a developer's measurement, built by benches/native/run.sh.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Vec = std::array<double, 3>;

struct Sphere { Vec c; double r; };
struct Box { Vec lo, hi; };
// A frame: centre and rotation (columns = local axes), dim x dim used.
struct Frame {
    Vec c{};
    double R[3][3]{};
    // Local coordinates R^T (p - c).
    Vec local(const Vec &p, int dim) const {
        Vec l{};
        for (int i = 0; i < dim; ++i)
            for (int j = 0; j < dim; ++j) l[i] += R[j][i] * (p[j] - c[j]);
        return l;
    }
    // planfig's rounding margin (src/geometry/oriented.rs): 1e-12 x (|a-c| + |b-c| + |c| + size).
    double margin(const Vec &a, const Vec &b, double size, int dim) const {
        double ma = 0, mb = 0, mc = 0;
        for (int i = 0; i < dim; ++i) {
            ma = std::max(ma, std::fabs(a[i] - c[i]));
            mb = std::max(mb, std::fabs(b[i] - c[i]));
            mc = std::max(mc, std::fabs(c[i]));
        }
        return 1e-12 * (ma + mb + mc + size);
    }
};
struct OBox { Frame f; Vec h{}; };
// A capped cylinder around the frame's last axis (z in 3D).
struct Cylinder { Frame f; double r = 0, hl = 0; };

// Slab test of the segment a + t d, t in [0, 1], against the box |x_i| <= h_i.
static bool slab_hits(const Vec &a, const Vec &d, const Vec &h, int dim) {
    double t0 = 0, t1 = 1;
    for (int i = 0; i < dim; ++i) {
        if (d[i] == 0) {
            if (a[i] < -h[i] || a[i] > h[i]) return false;
        } else {
            double u0 = (-h[i] - a[i]) / d[i], u1 = (h[i] - a[i]) / d[i];
            if (u0 > u1) std::swap(u0, u1);
            t0 = std::max(t0, u0);
            t1 = std::min(t1, u1);
            if (t0 > t1) return false;
        }
    }
    return true;
}

// Segment a-b against a capped cylinder (grown by `grow` and the margin): the caps bound t,
// and the squared distance from the axis, a convex quadratic, is minimised over that span.
static bool cylinder_hits(const Cylinder &cy, const Vec &a, const Vec &b, double grow, int dim) {
    const double m = cy.f.margin(a, b, std::max(cy.r, cy.hl), dim);
    const Vec la = cy.f.local(a, dim), lb = cy.f.local(b, dim);
    const int ax = dim - 1;
    const double h = cy.hl + grow + m, r = cy.r + grow + m;
    Vec d{};
    for (int i = 0; i < dim; ++i) d[i] = lb[i] - la[i];
    double t0 = 0, t1 = 1;
    if (d[ax] == 0) {
        if (std::fabs(la[ax]) > h) return false;
    } else {
        double u0 = (-h - la[ax]) / d[ax], u1 = (h - la[ax]) / d[ax];
        if (u0 > u1) std::swap(u0, u1);
        t0 = std::max(t0, u0);
        t1 = std::min(t1, u1);
        if (t0 > t1) return false;
    }
    auto rho = [&](double t) {
        double s = 0;
        for (int i = 0; i < ax; ++i) s += (la[i] + t * d[i]) * (la[i] + t * d[i]);
        return std::sqrt(s);
    };
    double best = std::min(rho(t0), rho(t1)), wd = 0, dd = 0;
    for (int i = 0; i < ax; ++i) { wd += la[i] * d[i]; dd += d[i] * d[i]; }
    if (dd > 0) {
        double tv = -wd / dd;
        if (tv > t0 && tv < t1) best = std::min(best, rho(tv));
    }
    return best <= r;
}

struct World {
    int dim = 2;
    Vec lo{}, hi{}, start{}, goal{};
    double step = 1.0, clearance = 0.0;
    std::vector<Sphere> spheres;
    std::vector<Box> boxes;
    std::vector<OBox> oboxes;
    std::vector<Cylinder> cylinders;

    bool oriented_hit(const Vec &a, const Vec &b) const {
        for (const auto &o : oboxes) {
            double size = 0;
            for (int i = 0; i < dim; ++i) size = std::max(size, o.h[i]);
            const double m = o.f.margin(a, b, size, dim);
            const Vec la = o.f.local(a, dim), lb = o.f.local(b, dim);
            Vec d{}, h{};
            for (int i = 0; i < dim; ++i) { d[i] = lb[i] - la[i]; h[i] = o.h[i] + clearance + m; }
            if (slab_hits(la, d, h, dim)) return true;
        }
        for (const auto &c : cylinders)
            if (cylinder_hits(c, a, b, clearance, dim)) return true;
        return false;
    }

    bool point_free(const Vec &p) const {
        for (const auto &s : spheres) {
            double d2 = 0;
            for (int i = 0; i < dim; ++i) d2 += (p[i] - s.c[i]) * (p[i] - s.c[i]);
            if (d2 <= (s.r + clearance) * (s.r + clearance)) return false;
        }
        for (const auto &b : boxes) {
            bool in = true;
            for (int i = 0; i < dim; ++i)
                in = in && p[i] >= b.lo[i] - clearance && p[i] <= b.hi[i] + clearance;
            if (in) return false;
        }
        return !oriented_hit(p, p);
    }

    // Exact: the segment's closest point to each sphere centre; the slab test for boxes.
    bool segment_free(const Vec &a, const Vec &b) const {
        Vec d{};
        double dd = 0;
        for (int i = 0; i < dim; ++i) { d[i] = b[i] - a[i]; dd += d[i] * d[i]; }
        for (const auto &s : spheres) {
            double t = 0;
            if (dd > 0) {
                for (int i = 0; i < dim; ++i) t += (s.c[i] - a[i]) * d[i];
                t = std::clamp(t / dd, 0.0, 1.0);
            }
            double d2 = 0;
            for (int i = 0; i < dim; ++i) {
                double q = a[i] + t * d[i] - s.c[i];
                d2 += q * q;
            }
            if (d2 <= (s.r + clearance) * (s.r + clearance)) return false;
        }
        for (const auto &bx : boxes) {
            double t0 = 0, t1 = 1;
            bool hit = true;
            for (int i = 0; i < dim && hit; ++i) {
                double lo = bx.lo[i] - clearance, hi = bx.hi[i] + clearance;
                if (d[i] == 0) {
                    hit = a[i] >= lo && a[i] <= hi;
                } else {
                    double u0 = (lo - a[i]) / d[i], u1 = (hi - a[i]) / d[i];
                    if (u0 > u1) std::swap(u0, u1);
                    t0 = std::max(t0, u0);
                    t1 = std::min(t1, u1);
                    hit = t0 <= t1;
                }
            }
            if (hit) return false;
        }
        return !oriented_hit(a, b);
    }
};

static Vec state_vec(const World &w, const ob::State *s) {
    const auto *r = s->as<ob::RealVectorStateSpace::StateType>();
    Vec v{};
    for (int i = 0; i < w.dim; ++i) v[i] = r->values[i];
    return v;
}

class ExactMotionValidator : public ob::MotionValidator {
public:
    ExactMotionValidator(const ob::SpaceInformationPtr &si, const World *w)
        : ob::MotionValidator(si), w_(w) {}
    bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
        bool ok = w_->segment_free(state_vec(*w_, s1), state_vec(*w_, s2));
        ok ? ++valid_ : ++invalid_;
        return ok;
    }
    bool checkMotion(const ob::State *s1, const ob::State *s2,
                     std::pair<ob::State *, double> &last) const override {
        bool ok = checkMotion(s1, s2);
        if (!ok) {
            if (last.first != nullptr) si_->copyState(last.first, s1);
            last.second = 0.0;
        }
        return ok;
    }

private:
    const World *w_;
};

static std::string bad_line;

static World read_world(std::istream &in) {
    World w;
    std::string line;
    auto read = [&](std::istringstream &ss, Vec &v) { for (int i = 0; i < w.dim; ++i) ss >> v[i]; };
    while (std::getline(in, line)) {
        std::istringstream ss(line);
        std::string key;
        ss >> key;
        if (key == "dim") ss >> w.dim;
        else if (key == "lo") read(ss, w.lo);
        else if (key == "hi") read(ss, w.hi);
        else if (key == "start") read(ss, w.start);
        else if (key == "goal") read(ss, w.goal);
        else if (key == "step") ss >> w.step;
        else if (key == "clearance") ss >> w.clearance;
        else if (key == "sphere") { Sphere s{}; ss >> s.r; read(ss, s.c); w.spheres.push_back(s); }
        else if (key == "box") { Box b{}; read(ss, b.lo); read(ss, b.hi); w.boxes.push_back(b); }
        else if (key == "obox" || key == "cylinder") {
            Frame f;
            double r = 0, hl = 0;
            Vec h{};
            if (key == "cylinder") ss >> r >> hl;
            read(ss, f.c);
            if (key == "obox") read(ss, h);
            for (int i = 0; i < w.dim; ++i)
                for (int j = 0; j < w.dim; ++j) ss >> f.R[i][j];
            if (!ss) bad_line = line;
            if (key == "obox") w.oboxes.push_back(OBox{f, h});
            else w.cylinders.push_back(Cylinder{f, r, hl});
        } else if (!key.empty()) bad_line = line;
    }
    return w;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s informed|star SECONDS RUNS [SEED] < scene.txt\n", argv[0]);
        return 2;
    }
    const std::string which = argv[1];
    const double seconds = std::atof(argv[2]);
    const int runs = std::atoi(argv[3]);
    ompl::RNG::setSeed(argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 1);
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const World w = read_world(std::cin);
    if (!bad_line.empty()) {
        std::fprintf(stderr, "ompl_native: cannot read the scene line \"%s\"\n", bad_line.c_str());
        return 2;
    }
    bool ok = (w.dim == 2 || w.dim == 3) && w.step > 0 && runs > 0 && seconds > 0;
    for (int i = 0; ok && i < w.dim; ++i) ok = w.lo[i] < w.hi[i];
    if (!ok) {
        std::fprintf(stderr, "ompl_native: no usable scene on standard input "
                             "(dim 2 or 3, bounds, a positive step) or bad arguments\n");
        return 2;
    }

    auto space = std::make_shared<ob::RealVectorStateSpace>(w.dim);
    ob::RealVectorBounds bounds(w.dim);
    for (int i = 0; i < w.dim; ++i) { bounds.setLow(i, w.lo[i]); bounds.setHigh(i, w.hi[i]); }
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([&](const ob::State *s) { return w.point_free(state_vec(w, s)); });
    si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, &w));
    si->setup();

    std::vector<double> lengths;
    std::vector<unsigned> iterations;
    int solved = 0;
    for (int run = 0; run < runs; ++run) {
        ob::ScopedState<> start(space), goal(space);
        for (int i = 0; i < w.dim; ++i) { start[i] = w.start[i]; goal[i] = w.goal[i]; }
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        pdef->setStartAndGoalStates(start, goal);
        pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
        std::shared_ptr<og::RRTstar> planner;
        if (which == "informed") planner = std::make_shared<og::InformedRRTstar>(si);
        else planner = std::make_shared<og::RRTstar>(si);
        planner->setRange(w.step);
        planner->setProblemDefinition(pdef);
        planner->setup();
        ob::PlannerStatus st = planner->solve(ob::timedPlannerTerminationCondition(seconds));
        double len = INFINITY;
        if (st == ob::PlannerStatus::EXACT_SOLUTION) {
            ++solved;
            len = pdef->getSolutionPath()->as<og::PathGeometric>()->length();
        }
        lengths.push_back(len);
        iterations.push_back(planner->numIterations());
        std::printf("run %d length %.4f iterations %u\n", run, len, planner->numIterations());
    }
    std::sort(lengths.begin(), lengths.end());
    std::sort(iterations.begin(), iterations.end());
    auto med = [](const auto &v) { size_t n = v.size(); return n % 2 ? double(v[n / 2]) : 0.5 * (double(v[n / 2 - 1]) + double(v[n / 2])); };
    std::printf("%s %.3f s: solved %d/%d, median length %.4f, median iterations %.0f\n",
                which.c_str(), seconds, solved, runs, med(lengths), med(iterations));
    return 0;
}
