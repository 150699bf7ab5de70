// Record and replay: a simulated session written as a TUM folder plays back through `tum:`
// with the same lock events, frame for frame.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eval/RecordSession.h"
#include "io/OpenSource.h"
#include "io/SourceError.h"
#include "io/TumRecorder.h"
#include "runtime/Pipeline.h"
#include "runtime/SessionEvents.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "support/TempFolder.h"

using namespace lasergrasp::core;
namespace fs = std::filesystem;

namespace {

class Replay : public lasergrasp::test::TempFolderTest {};

/// The object whose box centre the laser is aimed at in the demo scene's first frame.
cv::Point2f centreOfObject(SimulatedSource& source, std::size_t index) {
    const auto frame = source.grabWithTruth();
    const cv::Rect box = frame->truth.objects.at(index).box;
    return {box.x + box.width / 2.0f, box.y + box.height / 2.0f};
}

}  // namespace

TEST_F(Replay, ARecordedSimulatedSessionReplaysWithIdenticalLockEvents) {
    ParameterSet params;
    SimulatedSource live(demoScene(), params, false);
    Pipeline livePipeline(params);
    std::vector<std::string> liveEvents;
    {
        TumRecorder recorder(path("session"));
        for (int i = 0; i < 36; ++i) {
            // The aim moves from object to object and off the table, so the lock locks,
            // moves and releases during the session.
            if (i % 12 == 0) live.aimLaserAt(centreOfObject(live, std::size_t(i / 12)));
            if (i == 30) live.aimLaserAt({5.0f, 5.0f});
            const auto frame = std::make_shared<const Frame>(*live.grab());
            recorder.add(frame);
            liveEvents.push_back(frameEventLine(livePipeline.process(frame)));
        }
        const RecordingStats stats = recorder.finish();
        EXPECT_EQ(stats.frames, 36u);
        EXPECT_EQ(stats.dropped, 0u);
    }
    const auto replay = openSource(SourceUri::parse("tum:" + path("session")), {});
    Pipeline replayPipeline(params);
    std::vector<std::string> replayEvents;
    while (const auto frame = replay->grab()) {
        replayEvents.push_back(
            frameEventLine(replayPipeline.process(std::make_shared<const Frame>(*frame))));
    }
    ASSERT_EQ(replay->lastError(), "");
    ASSERT_EQ(replayEvents.size(), liveEvents.size());
    int locks = 0;
    for (std::size_t i = 0; i < liveEvents.size(); ++i) {
        const auto liveLine = nlohmann::json::parse(liveEvents[i]);
        const auto replayLine = nlohmann::json::parse(replayEvents[i]);
        EXPECT_EQ(replayLine["events"], liveLine["events"]) << "frame " << i;
        EXPECT_EQ(replayLine["lock"]["locked"], liveLine["lock"]["locked"]) << "frame " << i;
        EXPECT_EQ(replayLine["status"], liveLine["status"]) << "frame " << i;
        for (const auto& e : liveLine["events"]) locks += e == "locked" ? 1 : 0;
    }
    EXPECT_GE(locks, 2) << "the session must lock more than once to test anything";
}

TEST_F(Replay, RecordSessionWritesTheFolderTheEventsAndTheSimulationsTruth) {
    ParameterSet params;
    auto source = std::make_unique<SimulatedSource>(demoScene(), params, false);
    SimulatedSource* simulation = source.get();
    const RecordReport report = recordSession(
        std::move(source), simulation, std::make_unique<Pipeline>(params), params, path("rec"), 12);
    EXPECT_EQ(report.frames, 12u);
    EXPECT_EQ(report.dropped, 0u);
    EXPECT_EQ(report.error, "");
    EXPECT_GE(report.processed, 1u);
    std::ifstream truth(path("rec/truth/truth.jsonl"));
    int truthLines = 0;
    for (std::string line; std::getline(truth, line);) ++truthLines;
    EXPECT_EQ(truthLines, 12);
    EXPECT_TRUE(fs::exists(path("rec/truth/labels/0.png")));
    std::ifstream sessionFile(path("rec/session.json"));
    const auto session = nlohmann::json::parse(sessionFile);
    EXPECT_EQ(session["source"], "simulation: demo");
    EXPECT_TRUE(session["parameters"]["parameters"].contains("sim.seed")) << "a parameter file";
    std::ifstream eventsFile(path("rec/events.jsonl"));
    std::string first;
    ASSERT_TRUE(std::getline(eventsFile, first));
    EXPECT_TRUE(nlohmann::json::parse(first).contains("lock"));
    const auto replay = openSource(SourceUri::parse("tum:" + path("rec")), {});
    EXPECT_EQ(replay->info().frameCount, 12u) << "tum: ignores truth/";
}

TEST_F(Replay, ARecorderNeedsANewOrEmptyFolder) {
    write("full/file.txt", "something");
    EXPECT_THROW(TumRecorder(path("full")), SourceError);
}
