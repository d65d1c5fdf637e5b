// Loads a problem through the installed koopctl, simulates its PID controller and prints the
// tracking error of joint 1 at t = 4 s. Usage: downstream PROBLEM.json
#include <iostream>

#include "koopctl/app/commands.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/version.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: downstream PROBLEM.json\n";
    return 2;
  }
  try {
    koopctl::io::LoadOptions options;
    options.only = {"pid"};
    auto problem = koopctl::io::LoadProblem(argv[1], {"simulation.t_final=4.5"}, options);
    const auto run = koopctl::app::RunController(problem, problem.controllers.front());
    std::cout << "koopctl " << koopctl::kVersion << " " << run.summary["status"].get<std::string>()
              << " e1(4)=" << run.summary["metrics"]["error_at"]["4"][0].get<double>() << "\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
