// The ODR check's main: calls a function from each generated translation unit (tests/odr).
#include <cstdio>

int lbdem_odr_unit_a();
int lbdem_odr_unit_b();

int main() {
  const int a = lbdem_odr_unit_a(), b = lbdem_odr_unit_b();
  if (a != LBDEM_ODR_HEADERS || b != LBDEM_ODR_HEADERS) return 1;
  std::printf("both units include %d headers\n", a);
  return 0;
}
