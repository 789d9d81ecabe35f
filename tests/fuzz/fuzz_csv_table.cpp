// libFuzzer harness: io::read_csv_table, the reader of the reference-data tables.
#include <cmath>

#include "fuzz_util.hpp"
#include "lbdem/io/csv_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lbdem_fuzz::as_file(lbdem_fuzz::text(data, size), "table.csv");
  lbdem_fuzz::accept_input_errors([&] {
    const lbdem::io::CsvTable t = lbdem::io::read_csv_table(path);
    lbdem_fuzz::check(!t.names().empty(), "a table has a header");
    for (std::size_t k = 0; k < t.names().size(); ++k) {
      const auto& c = t.column(k);
      lbdem_fuzz::check(c.size() == t.rows(), "every column has every row");
      for (const double v : c) lbdem_fuzz::check(std::isfinite(v), "values are finite");
    }
  });
  return 0;
}
