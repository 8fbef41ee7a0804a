#pragma once
// What the classifier saw of one object in one frame, as a picture (`cboscan show`, and the report's
// misread frames): the depth image on the fixed colour scale with the area's box outlined (and the
// object's axes where it got a pose); the area's cells, slice by slice, as the frame read them
// (occupied, free, and why unseen) beside the closest template of the winning label and of the
// runner-up, the cells where each disagrees with the frame outlined in red; and the figures.
#include <cbostm/core/frame.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/match/closest_templates.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/viz/depth_picture.hpp>

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>

namespace cbostm {

struct InspectionPictureInput {
  const Frame& frame;  // as read; a depth view needs an organised frame, the cells do not
  Eigen::Isometry3d W_T_S = Eigen::Isometry3d::Identity();
  const ObjectSpec& object;
  const ObjectInspection& inspection;
  ClosestTemplates closest;
  std::string title;                 // e.g. the frame's file
  std::optional<std::string> truth;  // the true label where known (the report's misread frames)
  viz::DepthColourScale scale;
};

[[nodiscard]] std::string inspection_picture(const InspectionPictureInput& in, viz::PictureFormat format);
// Writes it atomically, PNG or SVG by the path's extension.
void write_inspection_picture(const std::filesystem::path& path, const InspectionPictureInput& in);

}  // namespace cbostm
