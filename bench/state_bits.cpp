// Prints, in hex, every bit of 2400 material updates (sharp, rounded, capped Mohr-Coulomb;
// rate-independent, Perzyna, forward Euler; the elastic law; double and float: stress, plastic
// strain, equivalent plastic strain, dissipation, tangent, status and work) and the state sizes.
// bench/state_bits.sh builds it against two commits and compares: a change meant to keep the
// perfectly plastic and elastic paths as they were shows no difference.
#include <icefrac/icefrac.hpp>
#include <cstdio>
#include <cstring>
#include <random>
using namespace icefrac;
template <class T> void hex(const T* p, int n){ for(int i=0;i<n;++i){ unsigned long long u=0; std::memcpy(&u,&p[i],sizeof(T)); std::printf("%llx ",u);} }
template <class M, class T> void run(const M& m, const char* name, std::mt19937& g){
  std::uniform_real_distribution<double> u(-1,1);
  typename M::State s;
  for(int k=0;k<200;++k){ Sym6<T> de; for(int i=0;i<6;++i) de[i]=T(u(g)*4e-4); T dt = T(0.5+u(g)*0.4);
    auto r=m.update_with_tangent(s,de,dt); std::printf("%s %d %d %d %d ", name, int(r.status), r.work.active_sets, r.work.newton_iterations, r.work.substeps);
    hex(r.state.stress.data(),6); hex(r.state.plastic_strain.data(),6); hex(&r.state.equivalent_plastic_strain,1); hex(&r.dissipation,1); hex(r.tangent.data(),36); std::printf("\n");
    if (k%7==0) s = typename M::State{}; else s=r.state; }
  std::printf("size %zu\n", sizeof(typename M::State));
}
template <class T> void all(){
  std::mt19937 g(7);
  auto el = IsotropicElastic<T>::from_young_poisson(T(9e9), T(0.3));
  MohrCoulomb<T> mc(T(1e6), deg(T(30)), deg(T(10)));
  MohrCoulomb<T, AbboSloan> rc(T(1e6), deg(T(30)), deg(T(10)), Rounding<T>{deg(T(25)), T(1e5)});
  run<decltype(Material(el, RateIndependent(mc))),T>(Material(el, RateIndependent(mc)), "ri", g);
  run<decltype(Material(el, Perzyna(mc, T(1e-9)))),T>(Material(el, Perzyna(mc, T(1e-9))), "pz", g);
  run<decltype(Material(el, RateIndependent(rc))),T>(Material(el, RateIndependent(rc)), "rr", g);
  auto wt = WithTensionCutoff(mc, T(0.5e6));
  run<decltype(Material(el, RateIndependent(wt))),T>(Material(el, RateIndependent(wt)), "wt", g);
  auto ex = Material(el, Perzyna(mc, T(1e-9)), ExplicitEuler{4});
  run<decltype(ex),T>(ex, "ex", g);
  run<decltype(Material<IsotropicElastic<T>>(el)),T>(Material<IsotropicElastic<T>>(el), "el", g);
}
int main(){ all<double>(); all<float>(); }
