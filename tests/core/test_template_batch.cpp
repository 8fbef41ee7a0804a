// A recording run's templates are stored all or none, and what a killed recorder left behind (its
// staged batch, its temporary files) is repaired and reported by the next one.
#include <cbostm/core/error.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

namespace {

using cbostm::test::TempDir;

// The pid of a process that has ended (and been reaped).
long dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

// "t<i>.yaml" (not "t" + std::to_string(i): GCC 12 warns falsely about it, -Wrestrict).
std::filesystem::path numbered(int i) {
  std::string name = "t";
  name += std::to_string(i);
  name += ".yaml";
  return name;
}

bool mentions(const std::vector<std::string>& notes, const std::string& part) {
  for (const auto& n : notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

TEST(TemplateBatch, NothingIsVisibleUntilCommitAndNothingStaysWithoutIt) {
  TempDir store;
  {
    cbostm::TemplateBatch batch(store.path());
    for (int i = 0; i < 10; ++i)
      std::ofstream(batch.stage(store / "ext_1" / numbered(i))) << "x";
    EXPECT_FALSE(std::filesystem::exists(store / "ext_1")) << "staged files are hidden";
  }  // dropped without commit (e.g. a write failed)
  EXPECT_EQ(files_in(store.path()), 0u);
  cbostm::TemplateBatch batch(store.path());
  for (int i = 0; i < 10; ++i) std::ofstream(batch.stage(store / "ext_1" / numbered(i))) << "x";
  batch.commit();
  EXPECT_EQ(files_in(store / "ext_1"), 10u);
  EXPECT_EQ(files_in(store.path()), 10u) << "no staging left";
  EXPECT_THROW((void)batch.stage("/elsewhere/t.yaml"), cbostm::Error);
}

TEST(TemplateBatch, WhatADeadRecorderLeftIsRepairedAndSaid) {
  TempDir store;
  const long dead = dead_pid();
  // Killed while staging: 4 of 10 written, no MANIFEST.
  const auto unfinished = store / (".batch-" + std::to_string(dead) + "-1");
  for (int i = 0; i < 4; ++i) store.write(".batch-" + std::to_string(dead) + "-1/ext_1/a" + std::to_string(i) + ".yaml", "x");
  // Killed while committing: MANIFEST written, one of its two files already moved.
  const std::string committing = ".batch-" + std::to_string(dead) + "-2";
  store.write(committing + "/ext_1/b1.yaml", "x");
  store.write("ext_1/b0.yaml", "x");
  store.write(committing + "/MANIFEST", "ext_1/b0.yaml\next_1/b1.yaml\n");
  // Temporary files: one of the dead process, one of a live one (this test).
  store.write("ext_1/c.yaml.tmp." + std::to_string(dead), "half");
  const auto live_tmp = store.write("ext_1/d.yaml.tmp." + std::to_string(getpid()), "half");
  // A live process's batch is left alone.
  store.write(".batch-" + std::to_string(getpid()) + "-3/ext_1/e.yaml", "x");

  const cbostm::TemplateBatch batch(store.path());
  EXPECT_FALSE(std::filesystem::exists(unfinished));
  EXPECT_FALSE(std::filesystem::exists(store / committing));
  EXPECT_TRUE(std::filesystem::exists(store / "ext_1" / "b0.yaml") && std::filesystem::exists(store / "ext_1" / "b1.yaml"));
  EXPECT_FALSE(std::filesystem::exists(store / "ext_1" / ("c.yaml.tmp." + std::to_string(dead))));
  EXPECT_TRUE(std::filesystem::exists(live_tmp));
  EXPECT_TRUE(std::filesystem::exists(store / (".batch-" + std::to_string(getpid()) + "-3")));
  const auto& notes = batch.recovered();
  EXPECT_TRUE(mentions(notes, "removed an unfinished batch of 4 files left by process " + std::to_string(dead))) << notes.size();
  EXPECT_TRUE(mentions(notes, "finished a batch of 2 files that process " + std::to_string(dead)));
  EXPECT_TRUE(mentions(notes, "removed 1 temporary files of processes no longer running"));
}

TEST(TemplateBatch, TheStoreDoesNotReadStagedFiles) {
  TempDir store;
  cbostm::TemplateBatch batch(store.path());
  std::ofstream(batch.stage(store / "ext_1" / "t.yaml")) << "not a template at all: [";
  cbostm::TemplateStore reader(store.path(), cbostm::TemplateStore::OnBadFile::fail);
  cbostm::Site site;
  EXPECT_NO_THROW(reader.refresh(site));
  EXPECT_TRUE(reader.all().empty());
}

}  // namespace
