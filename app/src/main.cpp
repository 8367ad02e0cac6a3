#include <glog/logging.h>

#include <inswb/app/cli.hpp>
#include <iostream>

int main(int argc, char** argv) {
  // Ceres reports line-search retries through glog; they are not for the user (SolveStatus is).
  FLAGS_minloglevel = google::GLOG_FATAL;
  google::InitGoogleLogging(argv[0]);
  return inswb::app::run_cli(argc, argv, std::cout, std::cerr);
}
