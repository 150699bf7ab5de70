#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <sys/stat.h>
#include <unistd.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "common/AtomicFile.h"
#include "pose/PoseStage.h"
#include "pose/TemplateLibrary.h"

using namespace lasergrasp::core;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

/// A small coloured cloud; `seed` changes positions, colours and the number of points.
CloudXYZRGBConstPtr makeCloud(int seed) {
    auto cloud = std::make_shared<CloudXYZRGB>();
    for (int i = 0; i < 5 + seed; ++i) {
        pcl::PointXYZRGB p;
        p.x = 0.01f * i + 0.1f * seed;
        p.y = -0.02f * i;
        p.z = 0.7f + 0.003f * i * seed;
        p.r = static_cast<std::uint8_t>(40 * seed + i);
        p.g = static_cast<std::uint8_t>(200 - i);
        p.b = static_cast<std::uint8_t>(17 * i);
        cloud->push_back(p);
    }
    return cloud;
}

/// A consistent k-view library with a tilted, shifted turntable, distinct clouds and VFHs.
/// `variant` changes every cloud and descriptor, as a second capture of the object would.
TemplateLibrary makeLibrary(int k, bool taught = true, int variant = 0) {
    TemplateLibrary library;
    library.name = "cup";
    library.kind = ObjectKind::Cup;
    library.k = k;
    library.capture = {"simulation: demo", "2026-12-14T09:30:00Z", 0.004};
    library.cameraFromTurntable =
        Eigen::Translation3d(0.05, -0.1, 0.8) *
        Eigen::AngleAxisd(-2.0, Eigen::Vector3d(1.0, 0.2, 0.0).normalized());
    for (int i = 0; i < k; ++i) {
        TemplateView view;
        view.index = i;
        view.yawRad = 2.0 * M_PI * i / k;
        view.cloud = makeCloud(1 + i + 3 * variant);
        for (std::size_t j = 0; j < view.vfh.size(); ++j) {
            view.vfh[j] = 0.1f * static_cast<float>(i + variant) + 0.013f * static_cast<float>(j);
        }
        library.views.push_back(view);
    }
    if (taught) {
        library.turntableFromGrasp = Eigen::Translation3d(0.0, 0.02, 0.09) *
                                     Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY());
    }
    return library;
}

void expectSameCloud(const CloudXYZRGB& a, const CloudXYZRGB& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].x, b[i].x) << "point " << i;
        EXPECT_EQ(a[i].y, b[i].y) << "point " << i;
        EXPECT_EQ(a[i].z, b[i].z) << "point " << i;
        EXPECT_EQ(a[i].r, b[i].r) << "point " << i;
        EXPECT_EQ(a[i].g, b[i].g) << "point " << i;
        EXPECT_EQ(a[i].b, b[i].b) << "point " << i;
    }
}

void expectSameLibrary(const TemplateLibrary& a, const TemplateLibrary& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.k, b.k);
    EXPECT_EQ(a.capture.source, b.capture.source);
    EXPECT_EQ(a.capture.createdUtc, b.capture.createdUtc);
    EXPECT_EQ(a.capture.voxelLeafM, b.capture.voxelLeafM);
    EXPECT_EQ(a.cameraFromTurntable.matrix(), b.cameraFromTurntable.matrix());
    ASSERT_EQ(a.turntableFromGrasp.has_value(), b.turntableFromGrasp.has_value());
    if (a.turntableFromGrasp) {
        EXPECT_EQ(a.turntableFromGrasp->matrix(), b.turntableFromGrasp->matrix());
    }
    ASSERT_EQ(a.views.size(), b.views.size());
    for (std::size_t i = 0; i < a.views.size(); ++i) {
        SCOPED_TRACE("view " + std::to_string(i));
        EXPECT_EQ(a.views[i].index, b.views[i].index);
        EXPECT_EQ(a.views[i].yawRad, b.views[i].yawRad);
        EXPECT_EQ(a.views[i].vfh, b.views[i].vfh);
        ASSERT_TRUE(a.views[i].cloud && b.views[i].cloud);
        expectSameCloud(*a.views[i].cloud, *b.views[i].cloud);
    }
}

/// Names of the files in `dir`, sorted.
std::vector<std::string> fileNames(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
}

class TemplateLibraryTest : public ::testing::Test {
protected:
    void SetUp() override {
        root_ = fs::temp_directory_path() /
                ("lasergrasp_template_library_" + std::to_string(::getpid()) + "_" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(root_);
        fs::create_directories(root_);
        dir_ = (root_ / "cup").string();
    }
    void TearDown() override { fs::remove_all(root_); }

    std::string metadataPath() const { return dir_ + "/metadata.json"; }

    Json readMetadata() const { return Json::parse(std::ifstream(metadataPath())); }

    void writeMetadata(const Json& meta) const { std::ofstream(metadataPath()) << meta.dump(2); }

    std::string cloudPath(int view) const {
        return dir_ + "/" + readMetadata()["views"][view]["cloud"].get<std::string>();
    }

    /// The message of the error loading dir_ throws; fails the test when it loads.
    std::string loadError() const {
        try {
            loadTemplateLibrary(dir_);
        } catch (const TemplateLibraryError& e) {
            return e.what();
        }
        ADD_FAILURE() << dir_ << " loaded although it is broken";
        return "";
    }

    fs::path root_;
    std::string dir_;
};

TEST_F(TemplateLibraryTest, RoundTripKeepsEveryFieldAndWritesTheDocumentedLayout) {
    const TemplateLibrary saved = makeLibrary(3);
    saveTemplateLibrary(saved, dir_);
    expectSameLibrary(saved, loadTemplateLibrary(dir_));

    const Json meta = readMetadata();
    EXPECT_EQ(meta["schema"], 1);
    EXPECT_EQ(meta["class"], "cup");
    EXPECT_EQ(meta["capture"]["created_utc"], "2026-12-14T09:30:00Z");
    ASSERT_EQ(meta["camera_from_turntable"].size(), 16u);
    EXPECT_EQ(meta["camera_from_turntable"][3].get<double>(), 0.05);  // row-major: x translation
    EXPECT_EQ(meta["turntable_from_grasp"].size(), 16u);
    ASSERT_EQ(meta["views"].size(), 3u);
    EXPECT_EQ(meta["views"][2]["vfh"].size(), 308u);
    // Three clouds and the metadata, and no temporary file left behind.
    EXPECT_EQ(fileNames(dir_).size(), 5u);  // and the writers' lock
    EXPECT_EQ(fileNames(dir_).front(), FolderWriteLock::kFileName);
    for (const std::string& name : fileNames(dir_)) EXPECT_EQ(name.find(".tmp"), std::string::npos);
}

TEST_F(TemplateLibraryTest, MeasuredUnevenTurnsOfAGuidedCaptureRoundTrip) {
    TemplateLibrary library = makeLibrary(4);
    const double measured[] = {0.0, 1.49, 3.2, 4.61};
    for (int i = 0; i < 4; ++i) library.views[std::size_t(i)].yawRad = measured[i];
    saveTemplateLibrary(library, dir_);
    expectSameLibrary(library, loadTemplateLibrary(dir_));
}

TEST_F(TemplateLibraryTest, UntaughtLibraryHasNoGraspOnDiskOrAfterLoading) {
    saveTemplateLibrary(makeLibrary(2, false), dir_);
    EXPECT_FALSE(readMetadata().contains("turntable_from_grasp"));
    EXPECT_FALSE(loadTemplateLibrary(dir_).turntableFromGrasp.has_value());
}

TEST_F(TemplateLibraryTest, ViewFromInitialTurnsAboutTheTurntableAxis) {
    // Turntable origin at (1, 2, 3) in the camera, its Z axis along camera -Y (Rx by +90 deg):
    // turntable (x, y, z) is camera (1 + x, 2 - z, 3 + y).
    TemplateLibrary library;
    library.k = 4;
    library.cameraFromTurntable =
        Eigen::Translation3d(1.0, 2.0, 3.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
    for (int i = 0; i < 4; ++i) library.views.push_back({i, M_PI / 2 * i, nullptr, {}});

    // Camera (2, 1.5, 3) is turntable (1, 0, 0.5); turned by 90 deg about Z it is (0, 1, 0.5),
    // which is camera (1, 1.5, 4).
    const Eigen::Vector3d moved = library.viewFromInitial(1) * Eigen::Vector3d(2.0, 1.5, 3.0);
    EXPECT_NEAR((moved - Eigen::Vector3d(1.0, 1.5, 4.0)).norm(), 0.0, 1e-12) << moved.transpose();
    // A point on the axis stays; view 0 is the initial template itself.
    const Eigen::Vector3d onAxis(1.0, 1.2, 3.0);
    EXPECT_NEAR((library.viewFromInitial(3) * onAxis - onAxis).norm(), 0.0, 1e-12);
    EXPECT_TRUE(library.viewFromInitial(0).matrix().isApprox(Eigen::Matrix4d::Identity()));
    EXPECT_THROW(library.viewFromInitial(-1), std::out_of_range);
    EXPECT_THROW(library.viewFromInitial(4), std::out_of_range);
}

TEST_F(TemplateLibraryTest, BadMetadataIsRejectedNamingTheFileAndField) {
    struct Case {
        const char* what;
        std::function<void(Json&)> edit;
        const char* message;
    };
    const std::vector<Case> cases = {
        {"newer schema", [](Json& m) { m["schema"] = 2; },
         "schema 2 is not supported (this build reads schema 1)"},
        {"no schema", [](Json& m) { m.erase("schema"); }, "schema is missing"},
        {"unknown class", [](Json& m) { m["class"] = "teapot"; }, "class \"teapot\" is unknown"},
        {"k above the views", [](Json& m) { m["k"] = 4; }, "k is 4 but there are 3 views"},
        {"k of zero", [](Json& m) { m["k"] = 0; }, "k is 0; a library needs at least one view"},
        {"k as text", [](Json& m) { m["k"] = "3"; }, "k must be an integer, not \"3\""},
        {"views out of order", [](Json& m) { std::swap(m["views"][0], m["views"][1]); },
         "views[0].index is 1; views must be numbered 0 .. k-1 in order"},
        {"turn not increasing", [](Json& m) { m["views"][2]["yaw_rad"] = 2.0; },
         "views[2].yaw_rad is 2; turns must increase from view to view, from 2.0943951 (view 1) "
         "to below 2*pi"},
        {"a full turn", [](Json& m) { m["views"][2]["yaw_rad"] = 6.3; },
         "views[2].yaw_rad is 6.3; turns must increase"},
        {"initial template turned", [](Json& m) { m["views"][0]["yaw_rad"] = 0.1; },
         "views[0].yaw_rad is 0.1 but view 0 is the initial template (0)"},
        {"short VFH", [](Json& m) { m["views"][2]["vfh"].erase(5); },
         "views[2].vfh has 307 values; a VFH has 308"},
        {"VFH entry not a number", [](Json& m) { m["views"][0]["vfh"][7] = nullptr; },
         "views[0].vfh[7] must be a number, not null"},
        {"VFH entry beyond float", [](Json& m) { m["views"][0]["vfh"][9] = 1e300; },
         "views[0].vfh[9] is not a finite float"},
        {"no voxel leaf", [](Json& m) { m["capture"].erase("voxel_leaf_m"); },
         "capture.voxel_leaf_m is missing"},
        {"matrix too short", [](Json& m) { m["camera_from_turntable"].erase(15); },
         "camera_from_turntable has 15 numbers; a 4x4 matrix, row by row, has 16"},
        {"scaled rotation", [](Json& m) { m["camera_from_turntable"][0] = 1.5; },
         "camera_from_turntable has a rotation that is not orthonormal"},
        {"grasp not numbers", [](Json& m) { m["turntable_from_grasp"][4] = "x"; },
         "turntable_from_grasp[4] must be a number, not \"x\""},
        {"cloud outside the folder",
         [](Json& m) { m["views"][1]["cloud"] = "../other/view_1.pcd"; },
         "views[1].cloud must be a file name in the library folder"},
    };
    saveTemplateLibrary(makeLibrary(3), dir_);
    const Json good = readMetadata();
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        Json meta = good;
        c.edit(meta);
        writeMetadata(meta);
        const std::string message = loadError();
        EXPECT_NE(message.find(metadataPath() + ": "), std::string::npos) << message;
        EXPECT_NE(message.find(c.message), std::string::npos) << message;
    }
    writeMetadata(good);
    EXPECT_NO_THROW(loadTemplateLibrary(dir_));  // so every rejection above came from its edit
}

TEST_F(TemplateLibraryTest, TruncatedMetadataIsNotValidJson) {
    saveTemplateLibrary(makeLibrary(3), dir_);
    std::stringstream text;
    text << std::ifstream(metadataPath()).rdbuf();
    std::ofstream(metadataPath(), std::ios::trunc) << text.str().substr(0, text.str().size() / 2);
    const std::string message = loadError();
    EXPECT_NE(message.find(metadataPath() + ": not valid JSON"), std::string::npos) << message;
}

/// `text` with its one `from` replaced by `to`; fails the test when `from` is not there.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST_F(TemplateLibraryTest, MissingOrCorruptCloudIsRejectedNamingThePcd) {
    struct Case {
        const char* what;
        std::function<std::string(const std::string&)> corrupt;
        const char* message;
    };
    // View 1 has 7 points of x, y, z, rgb. Garbage and a wrapping COUNT crash or hang PCL 1.13's
    // reader when it is not guarded.
    const std::vector<Case> cases = {
        {"garbage bytes",
         [](const std::string&) { return std::string("\x01\xffgarbage\0\x7f", 12); },
         "not a readable PCD file"},
        {"truncated body", [](const std::string& pcd) { return pcd.substr(0, pcd.size() - 10); },
         "not a readable PCD file (shorter than the 7 points its header announces)"},
        // PCL sums the point size in 32 bits: this COUNT wraps it round to the same size, and
        // the next one makes PCL's header reader allocate 4 GB per point (found by fuzz_pcd).
        {"COUNT wrapping to the same point size",
         [](const std::string& pcd) {
             return replaced(pcd, "COUNT 1 1 1 1", "COUNT 1 1 1 1073741825");
         },
         "its header announces a cloud of 28672 MiB, more than the 1024 MiB allowed"},
        {"COUNT making a point take 4 GB",
         [](const std::string& pcd) {
             return replaced(pcd, "COUNT 1 1 1 1", "COUNT 1 1 1 1053741825");
         },
         "its header announces a cloud of 28137 MiB, more than the 1024 MiB allowed"},
        // PCL reads header lines on in the body: this COUNT grows the point after the POINTS
        // line sized the data (found by fuzz_pcd).
        {"a COUNT line in the body",
         [](const std::string& pcd) {
             const std::string data = "DATA binary\n", count = "COUNT 1 1 1 1\n";
             const std::string header = replaced(pcd, "COUNT 1 1 1 1", "COUNT 1 1 1 0");
             const std::size_t body = header.find(data) + data.size();
             return header.substr(0, body) + count + header.substr(body + count.size());
         },
         "not a readable PCD file (its data does not fit its fields)"},
        {"a POINTS line in the body",
         [](const std::string& pcd) {
             const std::string data = "DATA binary\n", points = "POINTS 1000000000\n";
             const std::size_t body = pcd.find(data) + data.size();
             return pcd.substr(0, body) + points + pcd.substr(body + points.size());
         },
         "its header announces 1000000000 points, more than the 50000000 allowed"},
        {"no colour",
         [](const std::string& pcd) { return replaced(pcd, "x y z rgb", "x y z rgc"); },
         "has no rgb field"},
        {"no points",
         [](const std::string& pcd) {
             return replaced(replaced(pcd, "WIDTH 7", "WIDTH 0"), "POINTS 7", "POINTS 0");
         },
         "the cloud has no points"},
        // PCL's header reader allocates what the header announces (16 GB here, 44-88 s).
        {"a billion points announced",
         [](const std::string& pcd) {
             return replaced(replaced(pcd, "WIDTH 7", "WIDTH 1000000000"), "POINTS 7",
                             "POINTS 1000000000");
         },
         "its header announces 1000000000 points, more than the 50000000 allowed"},
        {"a coordinate that is not a number",
         [](const std::string& pcd) {
             // The body is binary, x first: the first point's x becomes a quiet NaN.
             const std::string data = "DATA binary\n";
             const std::size_t body = pcd.find(data) + data.size();
             return pcd.substr(0, body) + std::string("\x00\x00\xc0\x7f", 4) + pcd.substr(body + 4);
         },
         "point 0 is not finite"},
        {"more points announced than the file can hold",
         [](const std::string& pcd) { return replaced(pcd, "POINTS 7", "POINTS 4000000"); },
         "not a readable PCD file (shorter than the 4000000 points its header announces)"},
    };
    saveTemplateLibrary(makeLibrary(3), dir_);
    const std::string pcd = cloudPath(1);
    std::stringstream good;
    good << std::ifstream(pcd, std::ios::binary).rdbuf();
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        std::ofstream(pcd, std::ios::binary | std::ios::trunc) << c.corrupt(good.str());
        const auto start = std::chrono::steady_clock::now();
        const std::string message = loadError();
        EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
        EXPECT_NE(message.find(pcd + ": " + c.message), std::string::npos) << message;
    }
    std::ofstream(pcd, std::ios::binary | std::ios::trunc) << good.str();
    EXPECT_NO_THROW(loadTemplateLibrary(dir_));

    fs::remove(pcd);
    const std::string message = loadError();
    EXPECT_NE(message.find(pcd + ": missing (named by views[1].cloud of " + metadataPath()),
              std::string::npos)
        << message;
}

TEST_F(TemplateLibraryTest, AFolderOfLibrariesLoadsTheGoodOnesAndNamesTheOthers) {
    saveTemplateLibrary(makeLibrary(3), dir_);
    // A symlink loop, a library of an unknown schema, a folder without metadata, a file that is
    // no library and a hidden folder (neither said).
    fs::create_symlink(root_ / "loop-b", root_ / "loop-a");
    fs::create_symlink(root_ / "loop-a", root_ / "loop-b");
    fs::create_directories(root_ / "future");
    std::ofstream(root_ / "future" / "metadata.json") << R"({"schema": "1"})";
    fs::create_directories(root_ / "empty");
    fs::create_directories(root_ / ".hidden");
    std::ofstream(root_ / "notes.txt") << "not a library";
    std::vector<std::string> errors;
    const auto libraries = loadTemplateLibraries(root_.string(), errors);
    ASSERT_EQ(libraries.size(), 1u);
    EXPECT_EQ(libraries[0]->name, "cup");
    const std::string all = ::testing::PrintToString(errors);
    EXPECT_EQ(errors.size(), 4u) << all;
    EXPECT_NE(all.find((root_ / "loop-a").string() + ": cannot be read"), std::string::npos) << all;
    EXPECT_NE(all.find((root_ / "future" / "metadata.json").string()), std::string::npos) << all;
    EXPECT_NE(all.find((root_ / "empty" / "metadata.json").string() + ": missing"),
              std::string::npos)
        << all;
}

TEST_F(TemplateLibraryTest, AFolderOfLibrariesThatIsAFileIsSaid) {
    const fs::path file = root_ / "libraries.txt";
    std::ofstream(file) << "not a folder";
    std::vector<std::string> errors;
    EXPECT_TRUE(loadTemplateLibraries(file.string(), errors).empty());
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0], file.string() + ": not a folder of template libraries");
    errors.clear();
    EXPECT_TRUE(loadTemplateLibraries((root_ / "nothing-captured-yet").string(), errors).empty());
    EXPECT_TRUE(errors.empty()) << errors[0];
}

TEST_F(TemplateLibraryTest, MetadataThatIsNoRegularFileIsRefusedAtOnce) {
    fs::create_directories(dir_);
    ASSERT_EQ(mkfifo(metadataPath().c_str(), 0600), 0);  // opening it would wait for a writer
    const auto start = std::chrono::steady_clock::now();
    EXPECT_NE(loadError().find(metadataPath() + ": a FIFO, not a file"), std::string::npos)
        << loadError();
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
    fs::remove(metadataPath());
    fs::create_symlink(metadataPath(), metadataPath());
    EXPECT_NE(loadError().find(metadataPath() + ": cannot be read (Too many levels of symbolic"),
              std::string::npos)
        << loadError();
}

TEST_F(TemplateLibraryTest, TwoSavesAtOnceLeaveOneWholeLibraryAndTheLoserIsTold) {
    const TemplateLibrary three = makeLibrary(3, true, 0);
    const TemplateLibrary four = makeLibrary(4, true, 1);
    int refused = 0;
    for (int attempt = 0; attempt < 20; ++attempt) {
        std::atomic<bool> go{false};
        std::string errors[2];
        const auto save = [&](const TemplateLibrary& library, std::string& error) {
            while (!go) std::this_thread::yield();
            try {
                saveTemplateLibrary(library, dir_);
            } catch (const TemplateLibraryError& e) {
                error = e.what();
            }
        };
        std::thread first(save, std::cref(three), std::ref(errors[0]));
        std::thread second(save, std::cref(four), std::ref(errors[1]));
        go = true;
        first.join();
        second.join();
        EXPECT_TRUE(errors[0].empty() || errors[1].empty()) << errors[0] << errors[1];
        for (const std::string& error : errors) {
            if (error.empty()) continue;
            ++refused;
            EXPECT_NE(error.find("another save into " + dir_ + " is in progress"),
                      std::string::npos)
                << error;
        }
        // Whole: every view the metadata names is there, and nothing else but the lock.
        const TemplateLibrary loaded = loadTemplateLibrary(dir_);
        EXPECT_TRUE(loaded.k == 3 || loaded.k == 4) << loaded.k;
        EXPECT_EQ(fileNames(dir_).size(), std::size_t(loaded.k) + 2);
    }
    EXPECT_GT(refused, 0) << "the saves never overlapped: the test proved nothing";
}

TEST_F(TemplateLibraryTest, MissingFolderOrMetadataIsRejected) {
    std::string message = loadError();
    EXPECT_NE(message.find(dir_ + ": no such folder"), std::string::npos) << message;
    fs::create_directories(dir_);
    message = loadError();
    EXPECT_NE(message.find(metadataPath() + ": missing"), std::string::npos) << message;
}

TEST_F(TemplateLibraryTest, SavingFewerViewsOverALibraryLeavesTheNewOneAndNoStaleFiles) {
    saveTemplateLibrary(makeLibrary(5), dir_);
    const TemplateLibrary smaller = makeLibrary(2, true, 1);
    saveTemplateLibrary(smaller, dir_);
    expectSameLibrary(smaller, loadTemplateLibrary(dir_));
    EXPECT_EQ(fileNames(dir_).size(), 4u);  // two clouds, the metadata and the writers' lock
}

TEST_F(TemplateLibraryTest, SaveIntoAFileFailsWithoutTouchingIt) {
    const std::string file = (root_ / "not_a_folder").string();
    std::ofstream(file) << "keep";
    try {
        saveTemplateLibrary(makeLibrary(2), file);
        ADD_FAILURE() << "saved into a regular file";
    } catch (const TemplateLibraryError& e) {
        EXPECT_NE(std::string(e.what()).find(file + ": cannot save the library: it is a file"),
                  std::string::npos)
            << e.what();
    }
    std::stringstream content;
    content << std::ifstream(file).rdbuf();
    EXPECT_EQ(content.str(), "keep");
}

TEST_F(TemplateLibraryTest, FailedSavesLeaveTheOldLibraryWhole) {
    const TemplateLibrary old = makeLibrary(3);
    saveTemplateLibrary(old, dir_);

    // Rejected before anything is written.
    TemplateLibrary invalid = makeLibrary(3, true, 1);
    invalid.views[1].cloud = nullptr;
    EXPECT_THROW(saveTemplateLibrary(invalid, dir_), TemplateLibraryError);
    expectSameLibrary(old, loadTemplateLibrary(dir_));

    // Fails at the very end, after the new clouds are written: a folder where the temporary
    // metadata file would go stands for a crash or a full disk at that moment.
    fs::create_directory(metadataPath() + ".tmp");
    try {
        saveTemplateLibrary(makeLibrary(3, true, 1), dir_);
        ADD_FAILURE() << "the save succeeded although metadata.json could not be written";
    } catch (const TemplateLibraryError& e) {
        EXPECT_NE(std::string(e.what()).find(metadataPath() + ": cannot write the file"),
                  std::string::npos)
            << e.what();
    }
    expectSameLibrary(old, loadTemplateLibrary(dir_));
}

}  // namespace
