// furrow-server: placeholder until the service lands.
#include <cstdio>

int main() {
  std::puts("furrow-server: not yet implemented");
  return 1;
}
