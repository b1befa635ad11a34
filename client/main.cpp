// furrow: placeholder until the service lands.
#include <cstdio>

int main() {
  std::puts("furrow: not yet implemented");
  return 1;
}
