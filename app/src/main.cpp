#include <inswb/app/cli.hpp>

#include <iostream>

int main(int argc, char** argv) { return inswb::app::run_cli(argc, argv, std::cout, std::cerr); }
