// Must NOT compile: CommandLine::option binds only the listed value types (CliValue).
#include "lbdem/io/cli.hpp"

int main() {
  short n = 3;
  lbdem::io::CommandLine cli("p", "d");
  cli.option("--n", n, "a short is not a supported option type");
}
