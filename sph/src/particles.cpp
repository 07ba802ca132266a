// Particle storage: resizing and order-preserving removal across every array.
#include "diskgrav/sph/particles.hpp"

namespace diskgrav::sph {

const std::vector<Particles::Field>& Particles::fields() {
  static const std::vector<Field> f = {
      {"x", &Particles::x},           {"y", &Particles::y},
      {"vx", &Particles::vx},         {"vy", &Particles::vy},
      {"m", &Particles::m},           {"entropy", &Particles::entropy},
      {"h", &Particles::h},           {"sigma", &Particles::sigma},
      {"omega", &Particles::omega},   {"pressure", &Particles::pressure},
      {"sound", &Particles::sound},   {"divv", &Particles::divv},
      {"curlv", &Particles::curlv},   {"ax", &Particles::ax},
      {"ay", &Particles::ay},         {"dentropy", &Particles::dentropy},
      {"vsig", &Particles::vsig},     {"phi_self", &Particles::phi_self},
      {"phi_central", &Particles::phi_central},
      {"alpha", &Particles::alpha, true},  {"divv_old", &Particles::divv_old, true},
      {"held_r", &Particles::held_r, true},
  };
  return f;
}

void Particles::resize(std::size_t n) {
  for (const Field& f : fields()) (this->*f.member).resize(n, 0.0);
  id.resize(n, 0);
}

void Particles::compact(const std::vector<char>& keep) {
  const std::size_t n = size();
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    if (k != i) {
      for (const Field& f : fields()) (this->*f.member)[k] = (this->*f.member)[i];
      id[k] = id[i];
    }
    ++k;
  }
  resize(k);
}

}  // namespace diskgrav::sph
