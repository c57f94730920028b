// The Qt-free render session, driven headless as a host would drive it: frames only on change, a
// progressive full-data run with its index built on a worker thread (progress stages in order),
// cancel mid-run and restart on a camera change, a TF edit that re-composites without a new search,
// and two sessions at once — each image checked against a plain Renderer::render of the same view.
#include "GlTestContext.h"

#include "PhantomScene.h"
#include "render/FloatImageCompare.h"
#include "render/RenderSession.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <filesystem>
#include <thread>
#include <unistd.h>

using namespace mvr;
using mvr::test::GlContextTest;

namespace {

Scene fullScene(int n, std::uint64_t seed) {
    Scene s = test::phantomScene(n, 4, seed, "session-test");
    s.settings.mode = RenderMode::Full;
    FullDataParams& f = s.settings.fullData;
    f.exactMaxPoints = 0; // a real graph index, built by the session's worker job
    f.threads = 1;        // deterministic build: the reference render finds the same index
    f.memoryBudgetMB = 1; // several batches: a progressive run of several steps
    f.indexCache = (std::filesystem::temp_directory_path() / ("mvr-session-test-" + std::to_string(::getpid()))).string();
    return s;
}

Camera orbit(double n, double az) {
    Camera c;
    c.target = glm::dvec3(n / 2);
    c.eye = c.target + 1.8 * n * glm::dvec3(std::sin(az), 0.4, std::cos(az));
    return c;
}

struct Host { // what a host records of the callbacks
    std::vector<std::string> stages;
    std::vector<double> fractions;
    std::vector<bool> running;
};

void connect(RenderSession& s, Host& h) {
    s.onProgress([&h](double f, const std::string& st) {
        if (h.stages.empty() || h.stages.back() != st) h.stages.push_back(st);
        h.fractions.push_back(f);
    });
    s.onRunningChanged([&h](bool on) { h.running.push_back(on); });
}

// Calls frame() as a host's paint loop would until the session wants no more; returns the steps.
int runToEnd(RenderSession& s, const Scene& scene, const Camera& cam, int w, int h, int maxCalls = 20000) {
    int calls = 0;
    do {
        s.frame(scene, cam, w, h);
        if (s.pollIntervalMs() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(s.pollIntervalMs()));
    } while (s.wantsFrame() && ++calls < maxCalls);
    return calls;
}

std::vector<float> plainRender(HeadlessContext& ctx, const Scene& s, const Camera& cam, int w, int h) {
    Renderer r(ctx.limits());
    r.render(s, cam, w, h);
    return r.readFloat();
}

class RenderSessionTest : public GlContextTest {};

// A preclass scene with a session attached to a renderer: the set-up of the single-frame tests.
struct PreclassSession {
    explicit PreclassSession(const gl::GlLimits& limits) : r(limits) {
        s.settings.mode = RenderMode::Preclass;
        session.attach(&r);
    }
    Scene s = fullScene(12, 3);
    Renderer r;
    RenderSession session;
    const Camera cam = orbit(12, 0.3);
};

TEST_P(RenderSessionTest, DrawsOnlyWhenSomethingChanged) {
    PreclassSession f(context().limits());
    Scene& s = f.s;
    RenderSession& session = f.session;
    const Camera& cam = f.cam;
    EXPECT_TRUE(session.frame(s, cam, 32, 32).rendered);
    EXPECT_FALSE(session.frame(s, cam, 32, 32).rendered);
    EXPECT_FALSE(session.wantsFrame());
    s.tf.setRegionColor(0, Rgba{1, 0, 0, 0.5});
    EXPECT_TRUE(session.frame(s, cam, 32, 32).rendered);
    EXPECT_TRUE(session.frame(s, cam, 33, 32).rendered); // size
    EXPECT_EQ(session.renderCount(), 3);
    EXPECT_THROW(RenderSession().frame(s, cam, 8, 8), std::logic_error); // no renderer attached
}

TEST_P(RenderSessionTest, ProgressiveRunBuildsItsIndexOnAWorkerAndEndsAtThePlainImage) {
    pipeline::IndexProvider::shared().clear();
    const Scene s = fullScene(14, 11);
    const Camera cam = orbit(14, 0.7);
    const int w = 40, h = 36;
    Renderer r(context().limits());
    RenderSession session;
    Host host;
    connect(session, host);
    session.attach(&r);
    session.frame(s, cam, w, h);
    EXPECT_TRUE(session.running());
    EXPECT_TRUE(session.waitingForIndex()); // the first call only starts the job
    EXPECT_EQ(session.pollIntervalMs(), 30);
    EXPECT_FALSE(session.hasFrame());
    runToEnd(session, s, cam, w, h);
    ASSERT_TRUE(session.error().empty()) << session.error();
    EXPECT_FALSE(session.running());
    EXPECT_TRUE(session.hasFrame());
    EXPECT_GT(session.stepCount(), 1) << "the run should take several steps";
    ASSERT_FALSE(host.stages.empty());
    EXPECT_EQ(host.stages.front(), "index");
    EXPECT_EQ(host.stages.back(), "positions");
    EXPECT_EQ(host.fractions.back(), 1.0);
    EXPECT_EQ(host.running, (std::vector<bool>{true, false}));
    const std::vector<float> img = r.readFloat();
    const std::vector<float> ref = plainRender(context(), s, cam, w, h);
    const test::FloatDiff d = test::compareFloat(img, ref, w, h, 2.0 / 255.0);
    EXPECT_EQ(d.over, 0) << "max " << d.maxDiff * 255 << "/255";
}

// A worker's progress reports reach the host in order, every one, even when the host polls rarely
// (a loaded machine): a host counting a stage's intermediate reports must see them.
TEST_P(RenderSessionTest, EveryWorkerProgressReportArrivesInOrderWhenPolledRarely) {
    pipeline::IndexProvider::shared().clear();
    const Scene s = fullScene(24, 5);
    const Camera cam = orbit(24, 0.4);
    Renderer r(context().limits());
    RenderSession session;
    std::vector<std::pair<double, std::string>> seen;
    session.onProgress([&](double f, const std::string& st) { seen.emplace_back(f, st); });
    session.attach(&r);
    int calls = 0;
    do {
        session.frame(s, cam, 24, 24);
        std::this_thread::sleep_for(std::chrono::milliseconds(session.waitingForIndex() ? 150 : 0));
    } while (session.wantsFrame() && ++calls < 20000);
    ASSERT_TRUE(session.error().empty()) << session.error();
    int inside = 0;
    std::map<std::string, double> last;
    for (const auto& [f, st] : seen) {
        if (st.rfind("index:", 0) != 0) continue;
        if (f > 0.0 && f < 1.0) ++inside;
        if (last.count(st)) {
            EXPECT_GE(f, last[st]) << st << " went backwards";
        }
        last[st] = f;
    }
    EXPECT_GE(inside, 2) << "the index build's intermediate reports were lost";
}

TEST_P(RenderSessionTest, CancelStopsTheRunAndACameraChangeStartsANewOne) {
    const Scene s = fullScene(14, 11);
    const int w = 40, h = 36;
    Renderer r(context().limits());
    RenderSession session;
    session.attach(&r);
    Camera cam = orbit(14, 0.7);
    // Until the first step has drawn (the index may come from the job or from memory).
    while (session.stepCount() == 0) {
        session.frame(s, cam, w, h);
        ASSERT_TRUE(session.wantsFrame() || session.stepCount() > 0) << session.error();
        std::this_thread::sleep_for(std::chrono::milliseconds(session.pollIntervalMs()));
    }
    ASSERT_TRUE(session.running()) << "one step should not finish the run";
    session.cancel();
    EXPECT_FALSE(session.running());
    EXPECT_FALSE(session.wantsFrame());
    const int steps = session.stepCount();
    EXPECT_FALSE(session.frame(s, cam, w, h).rendered); // nothing changed: the partial image stays
    EXPECT_EQ(session.stepCount(), steps);
    cam = orbit(14, 1.4);
    runToEnd(session, s, cam, w, h);
    EXPECT_GT(session.stepCount(), steps + 1);
    EXPECT_FALSE(session.running());
    const test::FloatDiff d = test::compareFloat(r.readFloat(), plainRender(context(), s, cam, w, h), w, h, 2.0 / 255.0);
    EXPECT_EQ(d.over, 0) << "max " << d.maxDiff * 255 << "/255";
}

TEST_P(RenderSessionTest, ATfEditRecompositesInOneStepWithoutSearching) {
    Scene s = fullScene(14, 11);
    const int w = 40, h = 36;
    const Camera cam = orbit(14, 0.7);
    Renderer r(context().limits());
    RenderSession session;
    session.attach(&r);
    runToEnd(session, s, cam, w, h);
    ASSERT_FALSE(session.running());
    const std::int64_t searched = r.fullData().pipeline().stats().counts.searched;
    const int steps = session.stepCount();
    s.tf.setRegionColor(0, Rgba{0.9, 0.1, 0.1, 0.6});
    const SessionFrame f = session.frame(s, cam, w, h);
    EXPECT_TRUE(f.rendered);
    EXPECT_FALSE(session.running()) << "a colour edit is one re-composite";
    EXPECT_EQ(session.stepCount(), steps + 1);
    EXPECT_EQ(r.fullData().pipeline().stats().counts.searched, searched);
    const test::FloatDiff d = test::compareFloat(r.readFloat(), plainRender(context(), s, cam, w, h), w, h, 2.0 / 255.0);
    EXPECT_EQ(d.over, 0) << "max " << d.maxDiff * 255 << "/255";
}

TEST_P(RenderSessionTest, TwoSessionsAtOnceEachEndAtTheirOwnImage) {
    const Scene a = fullScene(14, 11), b = fullScene(12, 29);
    const Camera ca = orbit(14, 0.2), cb = orbit(12, 2.5);
    const int w = 36, h = 32;
    Renderer ra(context().limits()), rb(context().limits());
    RenderSession sa, sb;
    sa.attach(&ra);
    sb.attach(&rb);
    int calls = 0;
    do { // interleaved, as two views of one host would be painted
        sa.frame(a, ca, w, h);
        sb.frame(b, cb, w, h);
        std::this_thread::sleep_for(std::chrono::milliseconds(std::max(sa.pollIntervalMs(), sb.pollIntervalMs())));
    } while ((sa.wantsFrame() || sb.wantsFrame()) && ++calls < 20000);
    ASSERT_TRUE(sa.error().empty() && sb.error().empty()) << sa.error() << sb.error();
    EXPECT_TRUE(sa.hasFrame() && sb.hasFrame());
    const test::FloatDiff da = test::compareFloat(ra.readFloat(), plainRender(context(), a, ca, w, h), w, h, 2.0 / 255.0);
    const test::FloatDiff db = test::compareFloat(rb.readFloat(), plainRender(context(), b, cb, w, h), w, h, 2.0 / 255.0);
    EXPECT_EQ(da.over, 0);
    EXPECT_EQ(db.over, 0);
    // Not the same picture twice.
    EXPECT_GT(test::meanAbsDiff(ra.readFloat(), plainRender(context(), a, cb, w, h)), 0.0);
}

TEST_P(RenderSessionTest, ErrorsEndTheRunAndClearOnTheNextGoodFrame) {
    PreclassSession f(context().limits());
    Scene& s = f.s;
    RenderSession& session = f.session;
    const Camera& cam = f.cam;
    s.settings.stepSize = 50.0; // out of range: the renderer refuses the frame
    EXPECT_FALSE(session.frame(s, cam, 16, 16).rendered);
    EXPECT_NE(session.error().find("step_size"), std::string::npos) << session.error();
    EXPECT_FALSE(session.hasFrame());
    s.settings.stepSize = 0.5;
    EXPECT_TRUE(session.frame(s, cam, 16, 16).rendered);
    EXPECT_TRUE(session.error().empty());
}

MVR_INSTANTIATE_FOR_BACKENDS(RenderSessionTest);

} // namespace
