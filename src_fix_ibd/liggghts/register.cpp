// Inserting a fix style into the private Modify::fix_map without undefined behaviour: an
// explicit template instantiation may name a private member ([temp.explicit]/12, C++17
// [temp.spec]/6), and a friend function defined in it hands out the member pointer.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "lammps.h"
#include "modify.h"
#include "liggghts/fix_ibd_superquadric.h"
#include "liggghts/ibd_liggghts.hpp"
#ifdef IBD_HAVE_OPENCL
#include "opencl/engine.hpp"
#endif

namespace {

using FixCreatorFn = LAMMPS_NS::Fix* (*)(LAMMPS_NS::LAMMPS*, int, char**);
using FixMap = std::map<std::string, FixCreatorFn>;

struct FixMapTag {
    using type = FixMap* LAMMPS_NS::Modify::*;
    friend type member(FixMapTag);
};

template <class Tag, typename Tag::type M> struct Expose {
    friend typename Tag::type member(Tag) { return M; }
};
template struct Expose<FixMapTag, &LAMMPS_NS::Modify::fix_map>;

template <class T> LAMMPS_NS::Fix* create(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
    return new T(lmp, narg, arg);
}

}  // namespace

namespace ibd::lig {

void ibd_register_styles(LAMMPS_NS::LAMMPS* lmp) {
    FixMap* map = lmp->modify->*member(FixMapTag{});
    (*map)["ibd/superquadric"] = &create<LAMMPS_NS::FixIbdSuperquadric>;
#ifdef IBD_HAVE_OPENCL
    ibd::ocl::register_backend();  // backend opencl of the fix
#endif
}

}  // namespace ibd::lig

void ibd_register_styles(LAMMPS_NS::LAMMPS* lmp) { ibd::lig::ibd_register_styles(lmp); }

// The input command `clear` deletes Modify and creates a new one (LAMMPS::destroy, create,
// post_create), whose fix map holds only the compiled-in styles. This definition interposes
// libliggghts' LAMMPS::post_create (the library calls it through its PLT, so the executable's
// definition wins, ELF symbol interposition): it runs the library's own and then registers our
// styles again, so that a deck may use fix ibd/superquadric after `clear`.
void LAMMPS_NS::LAMMPS::post_create() {
    using PostCreate = void (*)(LAMMPS_NS::LAMMPS*);  // Itanium ABI: `this` as first argument
    static const auto library_post_create =
        reinterpret_cast<PostCreate>(dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6LAMMPS11post_createEv"));
    if (!library_post_create) {
        std::fprintf(stderr, "ERROR: liggghts-ibd: LAMMPS::post_create not found in libliggghts\n");
        std::fflush(stderr);
        std::abort();
    }
    library_post_create(this);
    ibd::lig::ibd_register_styles(this);
}
