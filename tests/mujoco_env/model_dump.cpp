#include "model_dump.hpp"

#include <cstdio>
#include <sstream>

namespace mdpo::env {

namespace {

// One record: `kind [index] key=value ...`, numbers with 12 significant digits.
class Record {
 public:
  Record(std::ostringstream& out, const char* kind, int index = -1) : out_(out) {
    out_ << kind;
    if (index >= 0) out_ << ' ' << index;
  }
  ~Record() { out_ << '\n'; }
  Record& num(const char* key, double v) {
    out_ << ' ' << key << '=' << fmt(v);
    return *this;
  }
  Record& vec(const char* key, const mjtNum* v, int n) {
    out_ << ' ' << key << '=';
    for (int i = 0; i < n; ++i) out_ << (i ? "," : "") << fmt(v[i]);
    return *this;
  }
  Record& ivec(const char* key, const int* v, int n) {
    out_ << ' ' << key << '=';
    for (int i = 0; i < n; ++i) out_ << (i ? "," : "") << v[i];
    return *this;
  }
  Record& str(const char* key, const char* v) {
    out_ << ' ' << key << '=' << v;
    return *this;
  }

 private:
  static std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return buf;
  }
  std::ostringstream& out_;
};

const char* name(const mjModel* m, mjtObj type, int id) {
  const char* n = id >= 0 ? mj_id2name(m, type, id) : nullptr;
  return n ? n : "";
}

const char* enum_name(int v, std::initializer_list<const char*> names) {
  int i = 0;
  for (const char* n : names) {
    if (i++ == v) return n;
  }
  return "?";
}

void sizes_and_options(std::ostringstream& o, const mjModel* m) {
  Record(o, "version").num("mj_version", mj_version());
  Record(o, "sizes")
      .num("nq", m->nq)
      .num("nv", m->nv)
      .num("nu", m->nu)
      .num("na", m->na)
      .num("nbody", m->nbody)
      .num("njnt", m->njnt)
      .num("ngeom", m->ngeom)
      .num("nsite", m->nsite)
      .num("ntendon", m->ntendon)
      .num("nwrap", m->nwrap)
      .num("neq", m->neq)
      .num("npair", m->npair)
      .num("nexclude", m->nexclude)
      .num("nsensor", m->nsensor)
      .num("nmocap", m->nmocap)
      .num("nmesh", m->nmesh)
      .num("nhfield", m->nhfield);
  Record(o, "info")
      .num("nkey", m->nkey)
      .num("nuser_body", m->nuser_body)
      .num("nuser_jnt", m->nuser_jnt)
      .num("nuser_geom", m->nuser_geom)
      .num("nuser_site", m->nuser_site)
      .num("nuser_tendon", m->nuser_tendon)
      .num("nuser_actuator", m->nuser_actuator)
      .num("nuser_sensor", m->nuser_sensor)
      .num("nconmax", m->nconmax)
      .num("njmax", m->njmax)
      .num("nstack", m->nstack)
      .num("nemax", m->nemax)
      .num("nuserdata", m->nuserdata)
      .num("ncam", m->ncam)
      .num("nlight", m->nlight);
  const mjOption& op = m->opt;
  Record(o, "option")
      .num("timestep", op.timestep)
      .num("apirate", op.apirate)
      .num("impratio", op.impratio)
      .num("tolerance", op.tolerance)
      .num("noslip_tolerance", op.noslip_tolerance)
      .num("mpr_tolerance", op.mpr_tolerance)
      .vec("gravity", op.gravity, 3)
      .vec("wind", op.wind, 3)
      .vec("magnetic", op.magnetic, 3)
      .num("density", op.density)
      .num("viscosity", op.viscosity)
      .num("o_margin", op.o_margin)
      .vec("o_solref", op.o_solref, mjNREF)
      .vec("o_solimp", op.o_solimp, mjNIMP)
      .str("integrator", enum_name(op.integrator, {"Euler", "RK4", "implicit"}))
      .str("collision", enum_name(op.collision, {"all", "predefined", "dynamic"}))
      .str("cone", enum_name(op.cone, {"pyramidal", "elliptic"}))
      .str("jacobian", enum_name(op.jacobian, {"dense", "sparse", "auto"}))
      .str("solver", enum_name(op.solver, {"PGS", "CG", "Newton"}))
      .num("iterations", op.iterations)
      .num("noslip_iterations", op.noslip_iterations)
      .num("mpr_iterations", op.mpr_iterations)
      .num("disableflags", op.disableflags)
      .str("disableflags_set", op.disableflags ? "some" : "none")
      .num("enableflags", op.enableflags)
      .str("enableflags_set", op.enableflags ? "some" : "none");
  Record(o, "stat").num("meaninertia", m->stat.meaninertia).num("meanmass", m->stat.meanmass);
  Record(o, "totalmass").num("mass", mj_getTotalmass(m));
  Record(o, "qpos0").vec("values", m->qpos0, m->nq);
  Record(o, "qpos_spring").vec("values", m->qpos_spring, m->nq);
}

void bodies_joints_geoms(std::ostringstream& o, const mjModel* m) {
  for (int i = 0; i < m->nbody; ++i) {
    Record(o, "body", i)
        .str("name", name(m, mjOBJ_BODY, i))
        .num("parent", m->body_parentid[i])
        .str("parent_name", name(m, mjOBJ_BODY, m->body_parentid[i]))
        .vec("pos", m->body_pos + 3 * i, 3)
        .vec("quat", m->body_quat + 4 * i, 4)
        .num("mass", m->body_mass[i])
        .vec("inertia", m->body_inertia + 3 * i, 3)
        .vec("ipos", m->body_ipos + 3 * i, 3)
        .vec("iquat", m->body_iquat + 4 * i, 4)
        .num("jntnum", m->body_jntnum[i])
        .num("geomnum", m->body_geomnum[i])
        .num("mocap", m->body_mocapid[i]);
  }
  for (int i = 0; i < m->njnt; ++i) {
    const int dof = m->jnt_dofadr[i], qadr = m->jnt_qposadr[i];
    // A free joint has 7 coordinates and 6 dofs, a ball 4 and 3, hinges and slides 1 and 1.
    const int type = m->jnt_type[i];
    const int nq = type == mjJNT_FREE ? 7 : type == mjJNT_BALL ? 4 : 1;
    const int nv = type == mjJNT_FREE ? 6 : type == mjJNT_BALL ? 3 : 1;
    Record(o, "joint", i)
        .str("name", name(m, mjOBJ_JOINT, i))
        .str("type", enum_name(m->jnt_type[i], {"free", "ball", "slide", "hinge"}))
        .num("body", m->jnt_bodyid[i])
        .str("body_name", name(m, mjOBJ_BODY, m->jnt_bodyid[i]))
        .num("qposadr", m->jnt_qposadr[i])
        .num("dofadr", dof)
        .vec("pos", m->jnt_pos + 3 * i, 3)
        .vec("axis", m->jnt_axis + 3 * i, 3)
        .num("limited", m->jnt_limited[i])
        .vec("range", m->jnt_range + 2 * i, 2)
        .num("margin", m->jnt_margin[i])
        .vec("solref_limit", m->jnt_solref + mjNREF * i, mjNREF)
        .vec("solimp_limit", m->jnt_solimp + mjNIMP * i, mjNIMP)
        .num("stiffness", m->jnt_stiffness[i])
        .vec("qpos0", m->qpos0 + qadr, nq)
        .vec("springref", m->qpos_spring + qadr, nq)
        .vec("damping", m->dof_damping + dof, nv)
        .vec("armature", m->dof_armature + dof, nv)
        .vec("frictionloss", m->dof_frictionloss + dof, nv)
        .vec("solref_friction", m->dof_solref + mjNREF * dof, mjNREF)
        .vec("solimp_friction", m->dof_solimp + mjNIMP * dof, mjNIMP);
  }
  for (int i = 0; i < m->ngeom; ++i) {
    Record(o, "geom", i)
        .str("name", name(m, mjOBJ_GEOM, i))
        .str("type", enum_name(m->geom_type[i], {"plane", "hfield", "sphere", "capsule",
                                                 "ellipsoid", "cylinder", "box", "mesh"}))
        .num("body", m->geom_bodyid[i])
        .str("body_name", name(m, mjOBJ_BODY, m->geom_bodyid[i]))
        .vec("size", m->geom_size + 3 * i, 3)
        .vec("pos", m->geom_pos + 3 * i, 3)
        .vec("quat", m->geom_quat + 4 * i, 4)
        .vec("friction", m->geom_friction + 3 * i, 3)
        .num("contype", m->geom_contype[i])
        .num("conaffinity", m->geom_conaffinity[i])
        .num("condim", m->geom_condim[i])
        .num("priority", m->geom_priority[i])
        .num("solmix", m->geom_solmix[i])
        .num("margin", m->geom_margin[i])
        .num("gap", m->geom_gap[i])
        .vec("solref", m->geom_solref + mjNREF * i, mjNREF)
        .vec("solimp", m->geom_solimp + mjNIMP * i, mjNIMP)
        .vec("fluid", m->geom_fluid + mjNFLUID * i, mjNFLUID)
        .num("dataid", m->geom_dataid[i]);
  }
}

void sites_and_tendons(std::ostringstream& o, const mjModel* m) {
  for (int i = 0; i < m->nsite; ++i) {
    Record(o, "site", i)
        .str("name", name(m, mjOBJ_SITE, i))
        .str("type", enum_name(m->site_type[i], {"plane", "hfield", "sphere", "capsule",
                                                 "ellipsoid", "cylinder", "box", "mesh"}))
        .num("body", m->site_bodyid[i])
        .str("body_name", name(m, mjOBJ_BODY, m->site_bodyid[i]))
        .vec("pos", m->site_pos + 3 * i, 3)
        .vec("quat", m->site_quat + 4 * i, 4)
        .vec("size", m->site_size + 3 * i, 3);
  }
  for (int i = 0; i < m->ntendon; ++i) {
    Record(o, "tendon", i)
        .str("name", name(m, mjOBJ_TENDON, i))
        .num("wrapadr", m->tendon_adr[i])
        .num("wrapnum", m->tendon_num[i])
        .num("limited", m->tendon_limited[i])
        .vec("range", m->tendon_range + 2 * i, 2)
        .num("margin", m->tendon_margin[i])
        .vec("solref_limit", m->tendon_solref_lim + mjNREF * i, mjNREF)
        .vec("solimp_limit", m->tendon_solimp_lim + mjNIMP * i, mjNIMP)
        .num("stiffness", m->tendon_stiffness[i])
        .num("damping", m->tendon_damping[i])
        .num("frictionloss", m->tendon_frictionloss[i])
        .vec("solref_friction", m->tendon_solref_fri + mjNREF * i, mjNREF)
        .vec("solimp_friction", m->tendon_solimp_fri + mjNIMP * i, mjNIMP)
        .num("lengthspring", m->tendon_lengthspring[i])
        .num("length0", m->tendon_length0[i]);
  }
  for (int i = 0; i < m->nwrap; ++i) {
    // Only fixed tendons here: a wrap entry is a joint and its coefficient.
    Record(o, "wrap", i)
        .str("type",
             enum_name(m->wrap_type[i], {"none", "joint", "pulley", "site", "sphere", "cylinder"}))
        .num("obj", m->wrap_objid[i])
        .str("obj_name", name(m, mjOBJ_JOINT, m->wrap_objid[i]))
        .num("prm", m->wrap_prm[i]);
  }
}

void actuators(std::ostringstream& o, const mjModel* m) {
  for (int i = 0; i < m->nu; ++i) {
    const int target = m->actuator_trnid[2 * i];
    Record(o, "actuator", i)
        .str("name", name(m, mjOBJ_ACTUATOR, i))
        .str("trntype", enum_name(m->actuator_trntype[i],
                                  {"joint", "jointinparent", "slidercrank", "tendon", "site"}))
        .ivec("trnid", m->actuator_trnid + 2 * i, 2)
        .str("target_name", name(m, mjOBJ_JOINT, target))
        .vec("gear", m->actuator_gear + 6 * i, 6)
        .num("cranklength", m->actuator_cranklength[i])
        .num("ctrllimited", m->actuator_ctrllimited[i])
        .vec("ctrlrange", m->actuator_ctrlrange + 2 * i, 2)
        .num("forcelimited", m->actuator_forcelimited[i])
        .vec("forcerange", m->actuator_forcerange + 2 * i, 2)
        .num("actlimited", m->actuator_actlimited[i])
        .vec("actrange", m->actuator_actrange + 2 * i, 2)
        .str("dyntype",
             enum_name(m->actuator_dyntype[i], {"none", "integrator", "filter", "muscle", "user"}))
        .str("gaintype", enum_name(m->actuator_gaintype[i], {"fixed", "affine", "muscle", "user"}))
        .str("biastype", enum_name(m->actuator_biastype[i], {"none", "affine", "muscle", "user"}))
        .vec("dynprm", m->actuator_dynprm + mjNDYN * i, mjNDYN)
        .vec("gainprm", m->actuator_gainprm + mjNGAIN * i, mjNGAIN)
        .vec("biasprm", m->actuator_biasprm + mjNBIAS * i, mjNBIAS);
  }
}

}  // namespace

std::string dump_model(const mjModel* m) {
  std::ostringstream o;
  sizes_and_options(o, m);
  bodies_joints_geoms(o, m);
  sites_and_tendons(o, m);
  actuators(o, m);
  return o.str();
}

}  // namespace mdpo::env
