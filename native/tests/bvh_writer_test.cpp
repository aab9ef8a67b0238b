// WriteBvhText / WriteBvh: invalid documents first, then the layout, then
// read -> write -> read round trips on the fixtures.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "poise/io/bvh.h"
#include "poise_test_paths.h"

namespace poise {
namespace {

const std::string kFixtures = POISE_FIXTURES_DIR;

// Hips > (Spine > Head [End Site]), (LeftLeg), built in code.
BvhDocument SmallDocument() {
  BvhDocument doc;
  doc.frame_time = 1.0 / 30;
  BvhJoint hips;
  hips.name = "Hips";
  hips.offset = {0, 90, 0};
  hips.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition,
                   BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation};
  BvhJoint spine;
  spine.name = "Spine";
  spine.parent = 0;
  spine.offset = {0, 10, 0.5};
  spine.channels = {BvhChannel::kZrotation, BvhChannel::kYrotation, BvhChannel::kXrotation};
  BvhJoint head;
  head.name = "Head";
  head.parent = 1;
  head.offset = {0, 20, 0};
  head.channels = {BvhChannel::kXrotation};
  head.end_site = Eigen::Vector3d(0, 8, 0);
  BvhJoint leg;
  leg.name = "LeftLeg";
  leg.parent = 0;
  leg.offset = {10, -40, 0};
  doc.joints = {hips, spine, head, leg};
  doc.frames = {{1, 2, 3, 4, 5, 6, 7, 8, 9, 10},
                {0.123456789012, -1e-7, 2.5e8, 0, -0.0, 1.0 / 3, 7, 8, 9, 10}};
  return doc;
}

// Every name, parent, channel, offset and value of `b` matches `a`, values to
// 1e-9 relative (and so to 1e-6 absolute for anything under 1000).
void ExpectSameDocument(const BvhDocument& a, const BvhDocument& b) {
  auto near = [](double x, double y) {
    return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x));
  };
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const BvhJoint& x = a.joints[j];
    const BvhJoint& y = b.joints[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent) << x.name;
    EXPECT_EQ(x.channels, y.channels) << x.name;
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(near(x.offset[i], y.offset[i])) << x.name;
    ASSERT_EQ(x.end_site.has_value(), y.end_site.has_value()) << x.name;
    if (x.end_site) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(near((*x.end_site)[i], (*y.end_site)[i])) << x.name;
      }
    }
  }
  EXPECT_TRUE(near(a.frame_time, b.frame_time));
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    ASSERT_EQ(a.frames[f].size(), b.frames[f].size()) << "frame " << f;
    for (std::size_t c = 0; c < a.frames[f].size(); ++c) {
      ASSERT_TRUE(near(a.frames[f][c], b.frames[f][c]))
          << "frame " << f << " value " << c << ": " << a.frames[f][c] << " vs " << b.frames[f][c];
    }
  }
}

void ExpectInvalid(const BvhDocument& doc, const std::string& part) {
  try {
    WriteBvhText(doc);
    ADD_FAILURE() << "no std::invalid_argument; expected one mentioning " << part;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// --- Documents that cannot be written ---------------------------------------

TEST(BvhWriterErrors, NoJoints) {
  BvhDocument doc = SmallDocument();
  doc.joints.clear();
  ExpectInvalid(doc, "expected at least one joint");
}

TEST(BvhWriterErrors, NoFrames) {
  BvhDocument doc = SmallDocument();
  doc.frames.clear();
  ExpectInvalid(doc, "expected at least one frame");
}

TEST(BvhWriterErrors, ParentAfterChild) {
  BvhDocument doc = SmallDocument();
  doc.joints[1].parent = 2;
  ExpectInvalid(doc, "expected every parent before its child, got parent 2");
  doc.joints[1].parent = -2;
  ExpectInvalid(doc, "got parent -2");
}

TEST(BvhWriterErrors, NameThatWouldNotReadBack) {
  BvhDocument doc = SmallDocument();
  for (const char* bad : {"", "Left Leg", "Leg{", "Leg\n"}) {
    doc.joints[3].name = bad;
    ExpectInvalid(doc, "expected joint names without whitespace");
  }
}

TEST(BvhWriterErrors, RowOfWrongLength) {
  BvhDocument doc = SmallDocument();
  doc.frames[1].pop_back();
  ExpectInvalid(doc, "expected 10 values in every frame, got 9 in frame 1");
}

TEST(BvhWriterErrors, NonFiniteValues) {
  BvhDocument doc = SmallDocument();
  doc.frames[0][4] = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalid(doc, "expected finite values");
  doc = SmallDocument();
  doc.joints[2].end_site = Eigen::Vector3d(0, INFINITY, 0);
  ExpectInvalid(doc, "expected finite OFFSETs");
}

TEST(BvhWriterErrors, FrameTimeNotPositive) {
  BvhDocument doc = SmallDocument();
  doc.frame_time = 0;
  ExpectInvalid(doc, "expected frame_time > 0");
}

TEST(BvhWriterErrors, UnwritablePath) {
  EXPECT_THROW(WriteBvh(SmallDocument(), "/nonexistent-dir/x/out.bvh"), std::runtime_error);
}

// --- Layout
// -------------------------------------------------------------------

TEST(BvhWriter, WritesTheCommonLayoutWithTabs) {
  const std::string text = WriteBvhText(SmallDocument());
  const std::string expected_head =
      "HIERARCHY\n"
      "ROOT Hips\n"
      "{\n"
      "\tOFFSET 0 90 0\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n"
      "\tJOINT Spine\n"
      "\t{\n"
      "\t\tOFFSET 0 10 0.5\n"
      "\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
      "\t\tJOINT Head\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0 20 0\n"
      "\t\t\tCHANNELS 1 Xrotation\n"
      "\t\t\tEnd Site\n"
      "\t\t\t{\n"
      "\t\t\t\tOFFSET 0 8 0\n"
      "\t\t\t}\n"
      "\t\t}\n"
      "\t}\n"
      "\tJOINT LeftLeg\n"
      "\t{\n"
      "\t\tOFFSET 10 -40 0\n"
      "\t\tCHANNELS 0\n"
      "\t}\n"
      "}\n"
      "MOTION\n"
      "Frames: 2\n"
      "Frame Time: 0.03333333333\n"
      "1 2 3 4 5 6 7 8 9 10\n";
  EXPECT_EQ(text.substr(0, expected_head.size()), expected_head);
}

TEST(BvhWriter, WritesTenSignificantDigits) {
  const std::string text = WriteBvhText(SmallDocument());
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  EXPECT_EQ(last, "0.123456789 -1e-07 250000000 0 -0 0.3333333333 7 8 9 10\n");
}

TEST(BvhWriter, ParentFirstOrderThatIsNotDepthFirstIsWrittenDepthFirst) {
  // Breadth first: Hips, Spine, LeftLeg, Head. The file lists joints depth
  // first (Hips, Spine, Head, LeftLeg), and each joint's values move with it.
  BvhDocument doc = SmallDocument();
  std::swap(doc.joints[2], doc.joints[3]);
  doc.joints[2].channels = {BvhChannel::kYrotation};  // LeftLeg
  // Rows: Hips(6) Spine(3) LeftLeg(1) Head(1).
  doc.frames = {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}};
  const BvhDocument back = ParseBvh(WriteBvhText(doc), "written");
  ASSERT_EQ(back.joints.size(), 4u);
  EXPECT_EQ(back.joints[2].name, "Head");
  EXPECT_EQ(back.joints[2].parent, 1);
  EXPECT_EQ(back.joints[3].name, "LeftLeg");
  EXPECT_EQ(back.joints[3].parent, 0);
  EXPECT_EQ(back.frames[0], (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 10, 9}));
}

TEST(BvhWriter, DeepChainIsWrittenWithoutRecursion) {
  BvhDocument doc;
  doc.frame_time = 0.1;
  for (int i = 0; i < 250; ++i) {
    BvhJoint j;
    j.name = "J" + std::to_string(i);
    j.parent = i - 1;
    j.offset = {0, 1, 0};
    j.channels = {BvhChannel::kZrotation};
    doc.joints.push_back(j);
  }
  doc.frames.assign(2, std::vector<double>(250, 1.5));
  ExpectSameDocument(doc, ParseBvh(WriteBvhText(doc), "written"));
}

TEST(BvhWriter, ValuesNearTheLargestDoubleStayReadable) {
  // Ten digits would round 1.7976931348623157e308 up to 1.797693135e+308,
  // which overflows on reading.
  BvhDocument doc = SmallDocument();
  doc.frames[0][0] = std::numeric_limits<double>::max();
  doc.frames[0][1] = -std::numeric_limits<double>::max();
  doc.frames[0][2] = std::numeric_limits<double>::denorm_min();
  const BvhDocument back = ParseBvh(WriteBvhText(doc), "written");
  EXPECT_EQ(back.frames[0][0], std::numeric_limits<double>::max());
  EXPECT_EQ(back.frames[0][1], -std::numeric_limits<double>::max());
  EXPECT_EQ(back.frames[0][2], std::numeric_limits<double>::denorm_min());
}

// --- Round trips
// ---------------------------------------------------------------

TEST(BvhWriter, RoundTripOfADocumentBuiltInCode) {
  const BvhDocument doc = SmallDocument();
  ExpectSameDocument(doc, ParseBvh(WriteBvhText(doc), "written"));
}

TEST(BvhWriter, RoundTripOfEveryFixture) {
  for (const char* name : {"six_channels_every_joint.bvh", "crlf_tabs_scientific.bvh",
                           "zyx_order.bvh", "end_sites.bvh", "mixed_channel_counts.bvh"}) {
    SCOPED_TRACE(name);
    const BvhDocument doc = ReadBvh(kFixtures + "/" + name);
    const std::string text = WriteBvhText(doc);
    ExpectSameDocument(doc, ParseBvh(text, name));
    // Writing is a fixed point: the text of the re-read document is the same.
    EXPECT_EQ(WriteBvhText(ParseBvh(text, name)), text);
  }
}

TEST(BvhWriter, WriteBvhThenReadBvh) {
  const std::string path = ::testing::TempDir() + "poise_bvh_writer_test.bvh";
  WriteBvh(SmallDocument(), path);
  ExpectSameDocument(SmallDocument(), ReadBvh(path));
  WriteBvh(ReadBvh(kFixtures + "/zyx_order.bvh"), path);  // replaces the file
  EXPECT_EQ(ReadBvh(path).joints[1].name, "LeftUpLeg");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace poise
