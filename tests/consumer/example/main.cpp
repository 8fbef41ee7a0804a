// A robot's program that only knows find_package(cbostm): it inspects a real Kinect frame
// (PCL's office1.pcd) through the one-call API, with the site and templates of docs/examples/office1.
//   consumer SITE TEMPLATES FRAME.pcd
#include <cbostm/inspector.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/version.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer SITE TEMPLATES FRAME\n");
    return 2;
  }
  try {
    const cbostm::Inspector inspector(argv[1], argv[2]);
    const cbostm::Frame frame = cbostm::read_frame(argv[3]);
    // The frame's VIEWPOINT is its sensor pose; a driver's buffer would come in as a FrameView
    // with the pose from TF.
    const cbostm::FrameInspection r = inspector.inspect(frame);
    if (!r.ok()) {
      std::fprintf(stderr, "consumer: %s\n", r.message.c_str());
      return 1;
    }
    for (const auto& o : r.objects)
      std::printf("cbostm %s: %s %s (score %.2f, %zu points)\n", CBOSTM_VERSION, o.object_id().c_str(), o.label.c_str(),
                  o.match.score, o.match.points);
    return r.objects.size() == 1 && r.objects[0].label == "closed" ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
