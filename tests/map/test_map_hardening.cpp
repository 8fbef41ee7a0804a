// The semantic map under misuse: two writers, a reader while the map is being created, read-only
// media, a damaged page, an export onto a directory.
#include <cbostm/core/error.hpp>
#include <cbostm/map/map_export.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/match/site.hpp>

#include "map_rows.hpp"
#include "run_command.hpp"
#include "error_of.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

namespace {

using cbostm::SemanticMap;
using cbostm::test::run_command;
using cbostm::test::error_of;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;

const char* kSite = R"(objects:
  - id: ext_1
    model: extinguisher
    area: { center: [0, 0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing]
)";

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A map with `frames` frames of one observation each, closed cleanly.
void fill(const std::filesystem::path& db, const cbostm::Site& site, int frames) {
  SemanticMap map(db);
  map.transaction([&] { map.sync_objects(site); });
  for (int i = 0; i < frames; ++i)
    map.transaction([&] {
      cbostm::MapFrame f;
      f.path = "/frames/a_fairly_long_directory_name_to_fill_pages/" + std::to_string(i) + ".pcd";
      f.stamp = 1000.0 + i;
      cbostm::MapObservation o;
      o.frame_id = map.add_frame(f);
      o.stamp = f.stamp;
      o.object_id = "ext_1";
      o.label = o.state = "present";
      (void)map.add_observation(o);
    });
}

class MapHardening : public ::testing::Test {
 protected:
  MapHardening() : site_(cbostm::load_site(dir_.write("site.yaml", kSite))) {}
  TempDir dir_;
  cbostm::Site site_;
};

TEST_F(MapHardening, ASecondWriterIsToldWhoHoldsTheMap) {
  const auto db = dir_ / "map.db";
  const SemanticMap first(db);
  const auto msg = error_of([&] { const SemanticMap second(db); });
  EXPECT_TRUE(has(msg, db.string() + ": the map is in use by another patrol (pid " + std::to_string(getpid()) + " on host"))
      << msg;
  const auto r = run_command(kCboscan + " patrol --site " + (dir_ / "site.yaml").string() + " --map " + db.string() +
                             " " + dir_.path().string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(has(r.err, "the map is in use by another patrol (pid " + std::to_string(getpid()))) << r.err;
  EXPECT_FALSE(has(r.err, "UNIQUE")) << r.err;
  // Readers are not writers: they still read it.
  const SemanticMap reader(db, SemanticMap::Access::read_only);
  EXPECT_EQ(reader.counts().frames, 0u);
}

TEST_F(MapHardening, TheLockDiesWithItsProcess) {
  const auto db = dir_ / "map.db";
  { const SemanticMap first(db); }
  EXPECT_EQ(error_of([&] { const SemanticMap again(db); }), "(no error)");
}

TEST_F(MapHardening, AReaderWaitsForAMapBeingCreated) {
  const auto db = dir_ / "map.db";
  std::ofstream(db).close();  // the patrol has created the file, not yet the schema
  std::thread writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    fill(db, site_, 1);
  });
  std::string msg = error_of([&] {
    const SemanticMap reader(db, SemanticMap::Access::read_only);
    EXPECT_EQ(reader.schema_version(), SemanticMap::kSchemaVersion);
  });
  writer.join();
  EXPECT_EQ(msg, "(no error)");
}

TEST_F(MapHardening, ADamagedPageIsRefusedOnOpenForWriting) {
  const auto db = dir_ / "map.db";
  fill(db, site_, 400);
  ASSERT_FALSE(std::filesystem::exists(dir_ / "map.db-wal")) << "closed cleanly";
  const auto size = std::filesystem::file_size(db);
  ASSERT_GT(size, 8u * 4096u);
  // The root page of the frames table, an interior b-tree page with 400 frames in it.
  const std::string page = cbostm::test::one(db, "SELECT rootpage FROM sqlite_master WHERE name = 'frames'");
  ASSERT_FALSE(page.empty());
  const long root = std::stol(page);
  ASSERT_GT(root, 1);
  {
    // Garbage over its cell pointers, as a bad sector or a stray write would leave it.
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp((root - 1) * 4096 + 12);
    const std::string junk(200, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const auto msg = error_of([&] { const SemanticMap map(db); });
  EXPECT_TRUE(has(msg, db.string() + ": the map is damaged (PRAGMA quick_check: ")) << msg;
  EXPECT_TRUE(has(msg, "start a new map or restore a backup")) << msg;
}

TEST_F(MapHardening, AMapOnReadOnlyMediaCanBeShownAndExported) {
  const auto media = dir_ / "media";
  std::filesystem::create_directories(media);
  fill(media / "map.db", site_, 3);
  ASSERT_FALSE(std::filesystem::exists(media / "map.db-wal"));
  std::filesystem::remove(media / "map.db.lock");
  ASSERT_EQ(::chmod(media.c_str(), 0555), 0);
  ASSERT_EQ(::chmod(dir_.path().c_str(), 0755), 0);
  // Root writes anywhere; run the reader as nobody, for whom the directory is read-only.
  const std::string as_reader = geteuid() == 0 ? "setpriv --reuid 65534 --regid 65534 --clear-groups " : "";
  auto r = run_command(as_reader + kCboscan + " map show --map " + (media / "map.db").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "ext_1")) << r.out;
  r = run_command(as_reader + kCboscan + " map export --format json --map " + (media / "map.db").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "\"frames\":3")) << r.out;
  ::chmod(media.c_str(), 0755);
}

TEST_F(MapHardening, ExportOntoADirectorySaysSo) {
  const auto db = dir_ / "map.db";
  fill(db, site_, 1);
  std::filesystem::create_directories(dir_ / "out");
  const auto r = run_command(kCboscan + " map export --format json --map " + db.string() + " --out " +
                             (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(has(r.err, (dir_ / "out").string() + ": is a directory")) << r.err;
  EXPECT_FALSE(has(r.err, "Success")) << r.err;
}

}  // namespace
