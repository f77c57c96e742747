// Meshes, polylines, planes and saved states in worlds: the hierarchy's casts against exact shapes, the files
// assimp reads as Gazebo reads them, the URIs, the errors, and the physics and lidar on a mesh.
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <cstdarg>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include "drl_nav/sim/episodes.h"
#include "drl_nav/sim/lidar.h"
#include "drl_nav/sim/mesh_io.h"
#include "drl_nav/sim/simulator.h"
#include "drl_nav/sim/trimesh.h"
#include "drl_nav/sim/world.h"

using namespace drl_nav;

namespace {

std::string tempDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "meshes_" + name;
  EXPECT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir + "/meshes").c_str()), 0);
  return dir;
}

// A box of `size` standing on z = 0 (its footprint centred on the origin), as triangles.
TriMesh standingBox(const Vec3& size) {
  const TriMesh m = boxMesh(size, 1e3);
  std::vector<Vec3> v = m.vertices();
  for (Vec3& p : v) p.z += 0.5 * size.z;
  return TriMesh(v, m.triangles());
}

std::string colladaText(const TriMesh& mesh, double meter, const std::string& up, const std::string& name) {
  std::ostringstream pos, idx;
  for (const Vec3& v : mesh.vertices()) pos << v.x << " " << v.y << " " << v.z << " ";
  for (const auto& t : mesh.triangles()) idx << t[0] << " " << t[1] << " " << t[2] << " ";
  std::ostringstream s;
  s << "<?xml version='1.0' encoding='utf-8'?>\n"
    << "<COLLADA xmlns='http://www.collada.org/2005/11/COLLADASchema' version='1.4.1'>"
    << "<asset><unit name='u' meter='" << meter << "'/><up_axis>" << up << "</up_axis></asset>"
    << "<library_geometries><geometry id='" << name << "' name='" << name << "'><mesh>"
    << "<source id='" << name << "-pos'><float_array id='" << name << "-arr' count='" << 3 * mesh.vertices().size()
    << "'>" << pos.str() << "</float_array><technique_common><accessor source='#" << name << "-arr' count='"
    << mesh.vertices().size() << "' stride='3'><param name='X' type='float'/><param name='Y' type='float'/>"
    << "<param name='Z' type='float'/></accessor></technique_common></source>"
    << "<vertices id='" << name << "-vtx'><input semantic='POSITION' source='#" << name << "-pos'/></vertices>"
    << "<triangles count='" << mesh.size() << "'><input semantic='VERTEX' source='#" << name
    << "-vtx' offset='0'/><p>" << idx.str() << "</p></triangles></mesh></geometry></library_geometries>"
    << "<library_visual_scenes><visual_scene id='scene'><node id='" << name << "_node' name='" << name
    << "_node'><instance_geometry url='#" << name << "'/></node></visual_scene></library_visual_scenes>"
    << "<scene><instance_visual_scene url='#scene'/></scene></COLLADA>\n";
  return s.str();
}

std::string stlText(const TriMesh& mesh) {
  std::ostringstream s;
  s << "solid m\n";
  for (const auto& t : mesh.triangles()) {
    s << "facet normal 0 0 0\nouter loop\n";
    for (auto i : t) s << "vertex " << mesh.vertices()[i].x << " " << mesh.vertices()[i].y << " " << mesh.vertices()[i].z << "\n";
    s << "endloop\nendfacet\n";
  }
  s << "endsolid m\n";
  return s.str();
}

std::string objText(const TriMesh& mesh) {
  std::ostringstream s;
  for (const Vec3& v : mesh.vertices()) s << "v " << v.x << " " << v.y << " " << v.z << "\n";
  for (const auto& t : mesh.triangles()) s << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return s.str();
}

MeshRequest request(const std::string& path) {
  MeshRequest r;
  r.path = path;
  return r;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string model(const std::string& name, const std::string& pose, const std::string& geometry) {
  return "<model name='" + name + "'><static>true</static><pose>" + pose + "</pose><link name='link'>"
         "<collision name='c'><geometry>" + geometry + "</geometry></collision></link></model>";
}

std::string world(const std::string& body) {
  return "<?xml version='1.0'?><sdf version='1.6'><world name='w'>" + body + "</world></sdf>";
}

const Obstacle& named(const World& w, const std::string& model) {
  for (const auto& ob : w.obstacles)
    if (ob.model == model) return ob;
  throw std::runtime_error("no obstacle of model " + model);
}

}  // namespace

TEST(TriMesh, CastsAndDistancesMatchTheExactBox) {
  const Vec3 size(1.2, 0.7, 0.9);
  const TriMesh mesh = boxMesh(size, 0.2);
  EXPECT_EQ(mesh.size(), 2u * 2u * (6 * 4 + 4 * 5 + 5 * 6));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3), a(-M_PI, M_PI), e(-0.5, 0.5);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 o(u(rng), u(rng), u(rng) * 0.2);
    if (std::abs(o.x) < 0.6 && std::abs(o.y) < 0.35) continue;  // from outside: the exact box reads 0 inside
    const double az = a(rng), el = e(rng);
    const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double exact = intersectBoxLocal(size * 0.5, o, d), got = mesh.intersect(o, d);
    if (std::isfinite(exact)) ++hits;
    if (std::isfinite(exact)) EXPECT_NEAR(got, exact, 1e-9) << i;
    else EXPECT_FALSE(std::isfinite(got)) << i;
    // Planar: the box's footprint, 0 inside.
    Obstacle box;
    box.size = size;
    EXPECT_NEAR(mesh.planarDistance(o.x, o.y), std::max(0.0, box.planarDistance(o.x, o.y)), 1e-9);
  }
  EXPECT_GT(hits, 100);
  // A limit: nothing beyond it.
  EXPECT_FALSE(std::isfinite(mesh.intersect(Vec3(-3, 0, 0), Vec3(1, 0, 0), 2.0)));
  EXPECT_NEAR(mesh.intersect(Vec3(-3, 0, 0), Vec3(1, 0, 0), 2.5), 2.4, 1e-12);
  EXPECT_THROW(TriMesh({Vec3()}, {{0, 0, 1}}), std::invalid_argument);
}

TEST(TriMesh, ALevelFanCutThroughThePlaneMatchesItsRaysOneByOne) {
  // A wall and an L, seen by a tilted sensor's level fan from several places: the fan's ranges are the rays'.
  std::vector<TriMesh> meshes;
  meshes.push_back(boxMesh(Vec3(12, 0.3, 1.2), 0.2));
  meshes.push_back(extrudePolygon({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 0.8));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3), a(-0.2, 0.2);
  const double az_min = -M_PI / 2, step = M_PI / 359;
  const auto dirs = RayCaster::ringDirections(0.0, az_min, step, 360);
  int hits = 0;
  for (const TriMesh& m : meshes)
    for (int k = 0; k < 20; ++k) {
      const Rot3 to_sensor = Rot3::fromRPY(a(rng), a(rng), 4 * a(rng) * M_PI);  // mesh frame -> sensor frame
      const Vec3 o(u(rng), -2.5 + 0.5 * u(rng), 0.4 + 0.1 * u(rng));
      std::vector<double> fan(360, kNoHit);
      m.castLevelFan(o, to_sensor, dirs, az_min, step, 0, 359, 8.0, fan);
      for (int i = 0; i < 360; ++i) {
        const double ray = m.intersect(o, to_sensor.transposed() * dirs[i], 8.0);
        if (std::isfinite(ray)) {
          ++hits;
          EXPECT_NEAR(fan[i], ray, 1e-9) << k << " " << i;
        } else {
          EXPECT_FALSE(std::isfinite(fan[i])) << k << " " << i;
        }
      }
    }
  EXPECT_GT(hits, 1000);
}

TEST(TriMesh, ExtrudedConcaveOutlineKeepsItsNotch) {
  // An L: the square [0, 2]^2 without its corner [1, 2]^2, 0.5 m high.
  const TriMesh l = extrudePolygon({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}}, 0.5);
  EXPECT_EQ(l.size(), 12u + 2u * 4u);  // six sides, two caps of four triangles
  EXPECT_NEAR(l.planarDistance(1.5, 1.5), 0.5, 1e-12);  // in the notch: half a metre from either inner face
  EXPECT_EQ(l.planarDistance(0.5, 1.5), 0.0);
  EXPECT_NEAR(l.intersect(Vec3(1.5, 3, 0.25), Vec3(0, -1, 0)), 2.0, 1e-12);  // down the notch to y = 1
  EXPECT_NEAR(l.intersect(Vec3(0.5, 3, 0.25), Vec3(0, -1, 0)), 1.0, 1e-12);  // the arm's end at y = 2
  EXPECT_NEAR(l.intersect(Vec3(0.5, 0.5, 2), Vec3(0, 0, -1)), 1.5, 1e-12);   // the roof
  // Clockwise input: the same solid.
  const TriMesh cw = extrudePolygon({{0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}, {0, 0}}, 0.5);
  EXPECT_NEAR(cw.planarDistance(1.5, 1.5), 0.5, 1e-12);
  EXPECT_THROW(extrudePolygon({{0, 0}, {1, 0}}, 1.0), std::invalid_argument);
  EXPECT_THROW(extrudePolygon({{0, 0}, {1, 0}, {2, 0}}, 1.0), std::invalid_argument);
  EXPECT_THROW(extrudePolygon({{0, 0}, {1, 0}, {0, 1}}, 0.0), std::invalid_argument);
}

TEST(TriMesh, EllipsoidAndCapsuleTessellations) {
  const TriMesh ell = roundMesh(Vec3(1.0, 0.5, 0.25), 0.0, 32, 16);
  EXPECT_NEAR(ell.intersect(Vec3(-3, 0, 0), Vec3(1, 0, 0)), 2.0, 1e-9);       // a vertex on the x axis
  EXPECT_NEAR(ell.intersect(Vec3(0, 0, 3), Vec3(0, 0, -1)), 2.75, 1e-9);      // the pole
  const TriMesh cap = roundMesh(Vec3(0.2, 0.2, 0.2), 1.0, 32, 16);
  EXPECT_NEAR(cap.intersect(Vec3(0, 0, 3), Vec3(0, 0, -1)), 3 - 0.7, 1e-9);   // the top of its cap
  EXPECT_NEAR(cap.intersect(Vec3(-2, 0, 0.4), Vec3(1, 0, 0)), 1.8, 1e-9);     // its side, straight
  EXPECT_NEAR(cap.planarDistance(1.0, 0.0), 0.8, 1e-9);
}

TEST(MeshFiles, ColladaStlAndObjReadAsGazeboReadsThem) {
  const std::string dir = tempDir("files");
  const TriMesh tall = standingBox(Vec3(1, 2, 4));
  // Collada: units of half a metre, Z up: 0.5 x 1 x 2 m, standing.
  write(dir + "/tall_z.dae", colladaText(tall, 0.5, "Z_UP", "tall"));
  TriMesh m = loadMeshFile(request(dir + "/tall_z.dae"));
  EXPECT_NEAR(m.hi().z - m.lo().z, 2.0, 1e-6);
  EXPECT_NEAR(m.hi().y - m.lo().y, 1.0, 1e-6);
  EXPECT_NEAR(m.lo().z, 0.0, 1e-6);
  // A Y-up file is read as written (Gazebo does not turn it): the same numbers.
  write(dir + "/tall_y.dae", colladaText(tall, 0.5, "Y_UP", "tall"));
  m = loadMeshFile(request(dir + "/tall_y.dae"));
  EXPECT_NEAR(m.hi().z - m.lo().z, 2.0, 1e-6);
  // STL and OBJ have no units: metres. Scale applies per axis.
  write(dir + "/tall.stl", stlText(tall));
  MeshRequest r = request(dir + "/tall.stl");
  r.scale = Vec3(2, 1, 0.5);
  m = loadMeshFile(r);
  EXPECT_NEAR(m.hi().x - m.lo().x, 2.0, 1e-6);
  EXPECT_NEAR(m.hi().z - m.lo().z, 2.0, 1e-6);
  write(dir + "/tall.obj", objText(tall));
  m = loadMeshFile(request(dir + "/tall.obj"));
  EXPECT_EQ(m.size(), 12u);
  EXPECT_NEAR(m.intersect(Vec3(-5, 0, 1), Vec3(1, 0, 0)), 4.5, 1e-6);
  // Submesh by name, centred.
  r = request(dir + "/tall_z.dae");
  r.submesh = "tall";
  r.center = true;
  m = loadMeshFile(r);
  EXPECT_NEAR(m.lo().z, -1.0, 1e-6);
  r.submesh = "nothing_of_that_name";
  try {
    loadMeshFile(r);
    FAIL() << "no MeshError";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("no submesh 'nothing_of_that_name'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tall"), std::string::npos) << e.what();
  }
  // Bad files say why.
  write(dir + "/empty.obj", "# nothing\n");
  EXPECT_THROW(loadMeshFile(request(dir + "/empty.obj")), MeshError);
  write(dir + "/junk.stl", "this is not a mesh\x01\x02");
  EXPECT_THROW(loadMeshFile(request(dir + "/junk.stl")), MeshError);
  EXPECT_THROW(loadMeshFile(request(dir + "/absent.dae")), MeshError);
}

TEST(World, MeshesPolylinesPlanesSpheresAndSavedStates) {
  const std::string dir = tempDir("world");
  const TriMesh tall = standingBox(Vec3(1, 2, 4));
  write(dir + "/meshes/tall.dae", colladaText(tall, 0.5, "Z_UP", "tall"));
  write(dir + "/meshes/crate.stl", stlText(standingBox(Vec3(0.5, 0.5, 0.5))));
  // A model in a model folder whose own mesh is named by model://, as downloaded models are.
  const std::string models = dir + "/my_models";
  ASSERT_EQ(std::system(("mkdir -p " + models + "/barrel/meshes").c_str()), 0);
  write(models + "/barrel/meshes/barrel.obj", objText(standingBox(Vec3(0.6, 0.6, 1.0))));
  write(models + "/barrel/model.config",
        "<?xml version='1.0'?><model><name>barrel</name><sdf version='1.6'>model.sdf</sdf></model>");
  write(models + "/barrel/model.sdf", "<?xml version='1.0'?><sdf version='1.6'>" +
                                          model("barrel", "0 0 0 0 0 0",
                                                "<mesh><uri>model://barrel/meshes/barrel.obj</uri></mesh>") +
                                          "</sdf>");
  const std::string body =
      model("tower", "4 0 0 0 0 0", "<mesh><uri>meshes/tall.dae</uri></mesh>") +
      model("crate", "0 4 0 0 0 0", "<mesh><uri>file://" + dir + "/meshes/crate.stl</uri><scale>2 2 2</scale></mesh>") +
      "<include><uri>model://barrel</uri><name>barrel_1</name><pose>-4 -4 0 0 0 0</pose></include>" +
      model("ell", "0 -4 0 0 0 0",
            "<polyline><point>0 0</point><point>2 0</point><point>2 1</point><point>1 1</point><point>1 2</point>"
            "<point>0 2</point><height>0.5</height></polyline>") +
      model("wall", "-4 0 0 0 0 0", "<plane><normal>1 0 0</normal><size>3 1</size></plane>") +
      model("ground", "0 0 0 0 0 0", "<plane><normal>0 0 1</normal><size>100 100</size></plane>") +
      model("ball", "6 6 0.4 0 0 0", "<sphere><radius>0.4</radius></sphere>") +
      // Saved from Gazebo after the crate was pushed: <state> puts it at (1, 5).
      "<state world_name='w'><model name='crate'><pose>1 5 0 0 0 0</pose><link name='link'><pose>1 5 0 0 0 0</pose>"
      "</link></model></state>";
  write(dir + "/w.sdf", world(body));
  setenv("GAZEBO_MODEL_PATH", models.c_str(), 1);
  const World w = loadWorld(dir + "/w.sdf", 0.3);
  unsetenv("GAZEBO_MODEL_PATH");
  for (const auto& warning : w.warnings) ADD_FAILURE() << warning;
  ASSERT_EQ(w.obstacles.size(), 6u);  // the ground plane is the simulator's own

  const Obstacle& tower = named(w, "tower");
  ASSERT_EQ(tower.type, ShapeType::Mesh);
  EXPECT_NEAR(tower.size.z, 2.0, 1e-6);
  EXPECT_NEAR(tower.pose.p.z, 1.0, 1e-6);  // re-centred on its box
  EXPECT_NEAR(tower.intersect(Vec3(0, 0, 0.3), Vec3(1, 0, 0)), 4.0 - 0.25, 1e-6);
  EXPECT_FALSE(std::isfinite(tower.intersect(Vec3(0, 0, 2.2), Vec3(1, 0, 0))));  // over its top at 2 m
  EXPECT_NEAR(tower.planarDistance(0, 0), 3.75, 1e-6);
  EXPECT_EQ(tower.planarDistance(4, 0.4), 0.0);

  const Obstacle& crate = named(w, "crate");  // at its saved place, twice its file's size
  EXPECT_NEAR(crate.pose.p.x, 1.0, 1e-6);
  EXPECT_NEAR(crate.pose.p.y, 5.0, 1e-6);
  EXPECT_NEAR(crate.size.x, 1.0, 1e-6);
  EXPECT_NEAR(w.clearance(1, 3), 1.5, 1e-6);

  const Obstacle& barrel = named(w, "barrel_1");
  EXPECT_NEAR(barrel.planarDistance(-4, -2), 1.7, 1e-6);

  const Obstacle& ell = named(w, "ell");
  EXPECT_NEAR(ell.planarDistance(1.5, -2.5), 0.5, 1e-6);  // in the L's notch
  EXPECT_NEAR(ell.intersect(Vec3(1.5, 0, 0.25), Vec3(0, -1, 0)), 3.0, 1e-6);

  const Obstacle& wall = named(w, "wall");  // the plane's rectangle, facing +x, its face on x = -4
  EXPECT_EQ(wall.type, ShapeType::Box);
  EXPECT_NEAR(wall.intersect(Vec3(0, 0, 0.2), Vec3(-1, 0, 0)), 4.0, 1e-6);
  EXPECT_FALSE(std::isfinite(wall.intersect(Vec3(0, 2, 0.2), Vec3(-1, 0, 0))));  // past its 3 m width
  EXPECT_NEAR(named(w, "ball").planarDistance(6, 5), 0.6, 1e-9);
}

TEST(World, BadMeshesAreSkippedNamingFileModelAndElement) {
  const std::string dir = tempDir("bad");
  write(dir + "/meshes/empty.obj", "# no faces\nv 0 0 0\n");
  const std::string body =
      model("ghost", "0 0 0 0 0 0", "<mesh><uri>meshes/missing.dae</uri></mesh>") +
      model("hollow", "2 0 0 0 0 0", "<mesh><uri>meshes/empty.obj</uri></mesh>") +
      model("pkg", "4 0 0 0 0 0", "<mesh><uri>package://no_such_pkg/meshes/x.stl</uri></mesh>") +
      model("hill", "6 0 0 0 0 0",
            "<heightmap><uri>file://nowhere.png</uri><size>1 1 1</size></heightmap>");
  write(dir + "/bad.sdf", world(body));
  const World w = loadWorld(dir + "/bad.sdf", 0.3);
  EXPECT_TRUE(w.obstacles.empty());
  ASSERT_EQ(w.warnings.size(), 4u);
  const auto has = [&](int i, const std::string& s) {
    EXPECT_NE(w.warnings[i].find(s), std::string::npos) << w.warnings[i];
  };
  for (int i = 0; i < 4; ++i) has(i, dir + "/bad.sdf");
  has(0, "model 'ghost'"), has(0, "ghost::link::c"), has(0, "meshes/missing.dae"), has(0, "no such file");
  has(1, "model 'hollow'"), has(1, "no triangles");
  has(2, "no_such_pkg");
  has(3, "model 'hill'"), has(3, "<heightmap>");
  // A polyline that is not a polygon is an error, not a skip: the file is wrong, not the simulator short.
  write(dir + "/line.sdf", world(model("line", "0 0 0 0 0 0",
                                       "<polyline><point>0 0</point><point>1 0</point><height>1</height></polyline>")));
  try {
    loadWorld(dir + "/line.sdf", 0.3);
    FAIL() << "no WorldError";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("line.sdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("polyline 0 of collision 'line::link::c'"), std::string::npos) << e.what();
  }
}

namespace {
// The simulator's test arena (walls' inner faces at +-5 m), its east wall a mesh of the same box.
World arena(bool mesh_east) {
  World w;
  w.file = "arena";
  auto wall = [&](const char* name, double x, double y, double yaw, bool mesh) {
    Obstacle o;
    o.name = o.model = name;
    o.size = Vec3(10.2, 0.2, 1.0);
    o.pose = Transform::planar(x, y, yaw, 0.5);
    if (mesh) o.type = ShapeType::Mesh, o.mesh = std::make_shared<const TriMesh>(boxMesh(o.size, 0.25));
    w.obstacles.push_back(o);
  };
  wall("north", 0, 5.1, 0, false);
  wall("south", 0, -5.1, 0, false);
  wall("east", 5.1, 0, M_PI / 2, mesh_east);
  wall("west", -5.1, 0, M_PI / 2, false);
  return w;
}
}  // namespace

TEST(Simulator, MeshWallsStopTheRobotAndReadAsTheirBoxes) {
  SimConfig c;
  c.lidar.noise_stddev = 0.0;
  c.odom.wheel_noise = 0.0;
  ResetOptions r;
  r.start = Pose2D{3.5, 0.3, 0.2};
  r.goal = std::array<double, 2>{-3.0, 0.0};
  Simulator boxes(arena(false), c), meshes(arena(true), c);
  boxes.reset(r);
  meshes.reset(r);
  // The same scan to float precision: the mesh is the box.
  const std::vector<float> a = boxes.observation().scan, b = meshes.observation().scan;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isfinite(a[i])) EXPECT_NEAR(a[i], b[i], 1e-4) << i;
    else EXPECT_FALSE(std::isfinite(b[i])) << i;
  }
  bool hit = false;
  for (int i = 0; i < 60 && !hit; ++i) hit = meshes.step(1.0, 0.0).collision;
  ASSERT_TRUE(hit);
  EXPECT_EQ(meshes.observation().collision_with, "east");
  EXPECT_LT(meshes.observation().pose.x, 5.0);  // stopped at the face, not driven through
}

TEST(RayCaster, MeshRingsMatchTheirExactBoxes) {
  // Boxes scattered about a pitched, rolled sensor, and the same boxes as meshes: ring by ring, the same ranges.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-6, 6), s(0.2, 3.0), a(-M_PI, M_PI);
  std::vector<Obstacle> boxes, meshes;
  for (int k = 0; k < 25; ++k) {
    Obstacle b;
    b.name = "b" + std::to_string(k);
    b.size = Vec3(s(rng), s(rng), s(rng) * 0.5);
    b.pose = Transform{Vec3(u(rng), u(rng), 0.5 * b.size.z), Rot3::fromRPY(0, 0, a(rng))};
    if (k == 0) b.size = Vec3(14, 0.2, 1.0), b.pose = Transform::planar(0, 4, 0.1, 0.5);  // a long wall
    boxes.push_back(b);
    b.type = ShapeType::Mesh;
    b.mesh = std::make_shared<const TriMesh>(boxMesh(b.size, 0.3));
    meshes.push_back(b);
  }
  const RayCaster exact(boxes), fan(meshes);
  const Transform sensor{Vec3(0.3, -0.2, 0.32), Rot3::fromRPY(0.03, -0.05, 0.7)};
  for (double el : {0.0, -0.12, 0.08, -0.26}) {
    const double az_min = -M_PI / 2, step = M_PI / 359;
    const auto dirs = RayCaster::ringDirections(el, az_min, step, 360);
    std::vector<double> want, got;
    exact.castRing(sensor, el, az_min, step, dirs, 10.0, false, want);
    fan.castRing(sensor, el, az_min, step, dirs, 10.0, false, got);
    int hits = 0;
    for (int i = 0; i < 360; ++i) {
      if (std::isfinite(want[i])) {
        ++hits;
        EXPECT_NEAR(got[i], want[i], 1e-9) << "el " << el << " ray " << i;
      } else EXPECT_FALSE(std::isfinite(got[i])) << "el " << el << " ray " << i;
    }
    EXPECT_GT(hits, 100) << el;
  }
}

TEST(MakeEpisodes, AMeshPartitionSplitsTheRoomsAsItsBoxesWould) {
  // Two rooms split at x = 0 by a mesh partition; its door (when there is one) a 1.2 m gap in it.
  auto rooms = [](bool door) {
    World w = arena(false);
    w.file = "mesh_rooms";
    auto part = [&](const char* name, double y0, double y1) {
      Obstacle o;
      o.name = o.model = name;
      o.size = Vec3(0.2, y1 - y0, 1.0);
      o.pose = Transform::planar(0, 0.5 * (y0 + y1), 0, 0.5);
      o.type = ShapeType::Mesh;
      o.mesh = std::make_shared<const TriMesh>(boxMesh(o.size, 0.2));
      w.obstacles.push_back(o);
    };
    if (door) part("part_s", -5, -0.6), part("part_n", 0.6, 5);
    else part("part", -5, 5);
    return w;
  };
  EpisodeDrawConfig c;
  c.count = 30;
  auto crossings = [](const std::vector<Episode>& eps) {
    int n = 0;
    for (const auto& e : eps) n += (e.start_x < 0) != (e.goal_x < 0);
    return n;
  };
  const World shut = rooms(false), open = rooms(true);
  const auto none = drawEpisodes(shut, c);
  ASSERT_EQ(none.size(), 30u);
  EXPECT_EQ(crossings(none), 0);
  EXPECT_GT(crossings(drawEpisodes(open, c)), 3);
  for (const auto& e : none) EXPECT_GE(shut.clearance(e.start_x, e.start_y), 0.3);
}

TEST(World, AnIncludeNamesPlacesAndFreezesTheModelItBrings) {
  // A model that is not static, brought in twice: once as it is (simulated as static, with a warning), once with
  // <static>true</static> in the include (no warning), each under its own name and pose.
  const std::string dir = tempDir("include");
  ASSERT_EQ(std::system(("mkdir -p " + dir + "/models/cart").c_str()), 0);
  write(dir + "/models/cart/model.config",
        "<?xml version='1.0'?><model><name>cart</name><sdf version='1.6'>model.sdf</sdf></model>");
  write(dir + "/models/cart/model.sdf",
        "<?xml version='1.0'?><sdf version='1.6'><model name='cart'><link name='link'><collision name='c'>"
        "<geometry><box><size>1 0.5 0.5</size></box></geometry></collision></link></model></sdf>");
  write(dir + "/w.sdf", world("<include><uri>model://cart</uri><name>loose</name><pose>1 2 0 0 0 0</pose></include>"
                              "<include><uri>model://cart</uri><name>fixed</name><pose>-3 0 0 0 0 1.5707963</pose>"
                              "<static>true</static></include>"));
  const World w = loadWorld(dir + "/w.sdf", 0.3);
  ASSERT_EQ(w.obstacles.size(), 2u);
  EXPECT_NEAR(named(w, "loose").pose.p.y, 2.0, 1e-9);
  EXPECT_NEAR(named(w, "fixed").pose.p.x, -3.0, 1e-9);
  EXPECT_NEAR(named(w, "fixed").pose.R.yaw(), M_PI / 2, 1e-6);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("model 'loose' is not <static>"), std::string::npos) << w.warnings[0];
}

namespace {
int ode_messages = 0;
void countOdeMessage(int, const char*, va_list) { ++ode_messages; }
}  // namespace

// Where two triangles share an edge, or two walls meet, ODE reports the same contact point twice; two identical rows
// make its LCP singular ("LCP internal error, s <= 0") and the push of that contact is whatever the solver gave up
// with. Each point is made into a joint once, so the solver stays quiet. The drive is the bench's: random commands
// among boxes and walls meshed as finely as an exporter would, reset at each collision.
TEST(Simulator, MeshContactsKeepODEsSolverQuiet) {
  World w;
  w.file = "meshed";
  auto add = [&](const std::string& name, double x, double y, double yaw, const Vec3& size) {
    Obstacle o;
    o.name = o.model = name;
    o.size = size;
    o.pose = Transform::planar(x, y, yaw, 0.5 * size.z);
    o.type = ShapeType::Mesh;
    o.mesh = std::make_shared<const TriMesh>(boxMesh(size, 0.08));
    w.obstacles.push_back(o);
  };
  for (const auto& [name, x, y, yaw] : {std::tuple<const char*, double, double, double>{"north", 0, 3.1, 0},
                                        {"south", 0, -3.1, 0}, {"east", 3.1, 0, M_PI / 2}, {"west", -3.1, 0, M_PI / 2}})
    add(name, x, y, yaw, Vec3(6.2, 0.2, 1.0));
  add("box_a", 1.2, 1.0, 0.3, Vec3(0.8, 0.6, 0.8));
  add("box_b", -1.3, -0.9, 0.0, Vec3(0.5, 1.2, 0.8));
  add("box_c", 1.0, -1.4, 0.8, Vec3(0.6, 0.6, 0.8));
  add("box_d", -1.0, 1.5, 0.0, Vec3(1.0, 0.4, 0.8));
  SimConfig c;
  Simulator sim(std::move(w), c);
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> v(0.0, 1.0), turn(-1.5, 1.5);
  ode_messages = 0;
  dSetMessageHandler(&countOdeMessage);
  int collisions = 0;
  sim.reset({});
  for (int i = 0; i < 20000; ++i) {
    const Observation& obs = sim.step(v(rng), turn(rng));
    collisions += obs.collision;
    if (obs.collision || obs.step >= 300) sim.reset({});
  }
  dSetMessageHandler(nullptr);
  EXPECT_GT(collisions, 50);  // the drive did press the robot into the meshes
  EXPECT_EQ(ode_messages, 0);
}
