// IFC models through IFC++ (ifcquery, Debian's 2019 snapshot): per-element triangle meshes with
// their storeys.
//
// IFC++ parses a STEP physical file (ISO 10303-21) into a BuildingModel: one object per entity
// instance, of its IFC4 class, with the inverse relations (ContainedInStructure, Decomposes,
// HasOpenings) resolved. An IFC2X3 file is read into the same IFC4 classes: the reader knows the
// attribute lists of both schemas, so an IFC2X3 IfcWall (8 attributes) becomes an IFC4 IfcWall
// (9, PredefinedType left unset). The schema this returns is the FILE_SCHEMA of the header,
// which is read here (IFC++ reports IFC4 for every model it builds).
//
// Geometry. IFC++'s GeometryConverter (header-only, on carve) turns a product's representation
// items into carve mesh sets in the product's own frame, with lengths already in metres (its
// UnitConverter scales every point and placement); ProductShapeData::getTransform() is the
// product of its IfcLocalPlacement chain, applied here to the vertices (the mesh sets themselves
// stay local). The openings of IfcRelVoidsElement are subtracted inside convertIfcProductShape
// (carve CSG, the opening's placement taken relative to the element's). Rather than
// GeometryConverter::convertGeometry, which converts every object definition, this loops over the
// elements the filter selects and calls the same per-product steps (convertIfcProductShape, then
// subtractOpeningsInRelatedObjects), so that each message IFC++ reports can be attributed to the
// element being converted and unselected elements cost nothing. Only closed mesh sets and open
// ones (surface models) of Body representations are kept; carve faces with more than three
// vertices are ear-clipped (carve::triangulate) and every triangle is wound like its face's
// plane normal.
//
// IFC++ reports through StatusCallback (printing to stdout when no callback is set, and in debug
// builds); every message it sends is routed into IfcModel::warnings here. Debian builds IFC++
// without OpenMP (ENABLE_OPENMP is not defined here either), so the conversion is serial and
// elements come in entity-id order: results are deterministic.
//
// Cost: parsing is linear in the file (0.2 s for the 2.4 MB duplex); geometry is per element,
// CSG dominating for elements with openings (0.1 s for the duplex's 230 elements).
//
// Reference: IFC4 ADD2 TC1, https://standards.buildingsmart.org/IFC/RELEASE/IFC4/ADD2_TC1/HTML/;
// IFC++ (ifcquery.com), GeometryConverter.h and ConverterOSG.h (its own mesh export).

#include <voxnav/io/ifc_import.h>

#include <ifcpp/geometry/Carve/GeometryConverter.h>
#include <ifcpp/model/BuildingModel.h>
#include <ifcpp/model/UnitConverter.h>
#include <ifcpp/reader/ReaderSTEP.h>

#include <ifcpp/IFC4/include/IfcBeam.h>
#include <ifcpp/IFC4/include/IfcBuildingElementProxy.h>
#include <ifcpp/IFC4/include/IfcBuildingStorey.h>
#include <ifcpp/IFC4/include/IfcColumn.h>
#include <ifcpp/IFC4/include/IfcCovering.h>
#include <ifcpp/IFC4/include/IfcCurtainWall.h>
#include <ifcpp/IFC4/include/IfcDistributionElement.h>
#include <ifcpp/IFC4/include/IfcDoor.h>
#include <ifcpp/IFC4/include/IfcElement.h>
#include <ifcpp/IFC4/include/IfcFeatureElementSubtraction.h>
#include <ifcpp/IFC4/include/IfcFooting.h>
#include <ifcpp/IFC4/include/IfcFurnishingElement.h>
#include <ifcpp/IFC4/include/IfcGloballyUniqueId.h>
#include <ifcpp/IFC4/include/IfcLabel.h>
#include <ifcpp/IFC4/include/IfcLengthMeasure.h>
#include <ifcpp/IFC4/include/IfcMember.h>
#include <ifcpp/IFC4/include/IfcOpeningElement.h>
#include <ifcpp/IFC4/include/IfcPile.h>
#include <ifcpp/IFC4/include/IfcPlate.h>
#include <ifcpp/IFC4/include/IfcProduct.h>
#include <ifcpp/IFC4/include/IfcRailing.h>
#include <ifcpp/IFC4/include/IfcRamp.h>
#include <ifcpp/IFC4/include/IfcRampFlight.h>
#include <ifcpp/IFC4/include/IfcRelAggregates.h>
#include <ifcpp/IFC4/include/IfcRelContainedInSpatialStructure.h>
#include <ifcpp/IFC4/include/IfcRelFillsElement.h>
#include <ifcpp/IFC4/include/IfcRelVoidsElement.h>
#include <ifcpp/IFC4/include/IfcRoof.h>
#include <ifcpp/IFC4/include/IfcSlab.h>
#include <ifcpp/IFC4/include/IfcSpace.h>
#include <ifcpp/IFC4/include/IfcSpatialElement.h>
#include <ifcpp/IFC4/include/IfcStair.h>
#include <ifcpp/IFC4/include/IfcStairFlight.h>
#include <ifcpp/IFC4/include/IfcWall.h>
#include <ifcpp/IFC4/include/IfcWindow.h>

#include <carve/triangulator.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <mutex>
#include <set>
#include <string_view>
#include <unordered_set>

#include <voxnav/core/errors.h>
#include <voxnav/io/text_file.h>

namespace voxnav::io {

namespace {

/// UTF-8 of IFC++'s wide strings (wchar_t holds a code point on Linux).
std::string utf8(const std::wstring& w) {
  std::string s;
  s.reserve(w.size());
  for (wchar_t wc : w) {
    const auto c = static_cast<std::uint32_t>(wc);
    if (c < 0x80) {
      s += static_cast<char>(c);
    } else if (c < 0x800) {
      s += static_cast<char>(0xC0 | (c >> 6));
      s += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      s += static_cast<char>(0xE0 | (c >> 12));
      s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (c >> 18));
      s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return s;
}

std::string nameOf(const IfcRoot& root) { return root.m_Name ? utf8(root.m_Name->m_value) : std::string(); }
std::string globalIdOf(const IfcRoot& root) { return root.m_GlobalId ? utf8(root.m_GlobalId->m_value) : std::string(); }

/// "IfcWallStandardCase #42 'Basic Wall'", how warnings name an entity.
std::string describeEntity(const BuildingEntity& entity) {
  std::string s = std::string(entity.className()) + " #" + std::to_string(entity.m_entity_id);
  if (const auto* root = dynamic_cast<const IfcRoot*>(&entity)) s += " '" + nameOf(*root) + "'";
  return s;
}

// ---- base classes --------------------------------------------------------------------------

template <typename T>
bool derivesFrom(const IfcProduct& p) {
  return dynamic_cast<const T*>(&p) != nullptr;
}

struct BaseClassTest {
  const char* name;
  bool (*test)(const IfcProduct&);
};

// The order io::IfcElement::baseClass tries them (none of them derives from another in IFC4, so the
// order only matters for readers; IfcStairFlight is not an IfcStair, IfcCurtainWall not an IfcWall).
const BaseClassTest kBaseClasses[] = {
    {"IfcWall", derivesFrom<IfcWall>},
    {"IfcSlab", derivesFrom<IfcSlab>},
    {"IfcRoof", derivesFrom<IfcRoof>},
    {"IfcStair", derivesFrom<IfcStair>},
    {"IfcStairFlight", derivesFrom<IfcStairFlight>},
    {"IfcRamp", derivesFrom<IfcRamp>},
    {"IfcRampFlight", derivesFrom<IfcRampFlight>},
    {"IfcRailing", derivesFrom<IfcRailing>},
    {"IfcColumn", derivesFrom<IfcColumn>},
    {"IfcBeam", derivesFrom<IfcBeam>},
    {"IfcCovering", derivesFrom<IfcCovering>},
    {"IfcFurnishingElement", derivesFrom<IfcFurnishingElement>},
    {"IfcDoor", derivesFrom<IfcDoor>},
    {"IfcWindow", derivesFrom<IfcWindow>},
    {"IfcMember", derivesFrom<IfcMember>},
    {"IfcPlate", derivesFrom<IfcPlate>},
    {"IfcCurtainWall", derivesFrom<IfcCurtainWall>},
    {"IfcBuildingElementProxy", derivesFrom<IfcBuildingElementProxy>},
    {"IfcFooting", derivesFrom<IfcFooting>},
    {"IfcPile", derivesFrom<IfcPile>},
    {"IfcSpace", derivesFrom<IfcSpace>},
    {"IfcOpeningElement", derivesFrom<IfcOpeningElement>},
    {"IfcDistributionElement", derivesFrom<IfcDistributionElement>},
};

std::string baseClassOf(const IfcProduct& product) {
  for (const auto& b : kBaseClasses) {
    if (b.test(product)) return b.name;
  }
  return "IfcElement";
}

// ---- messages ------------------------------------------------------------------------------

/// Collects what IFC++ reports, naming the entity it is about or, when the message names none,
/// the element being converted.
struct MessageSink {
  std::vector<std::string> messages;
  std::set<std::string> seen;
  std::string current;  ///< describeEntity of the element being converted, "" outside conversion

  void add(std::string text) {
    if (seen.insert(text).second) messages.push_back(std::move(text));
  }

  /// Runs one geometry step of the current element: what carve or IFC++ throws becomes a message
  /// naming the element (out of memory is not a message: it propagates).
  template <class Step>
  void guard(Step&& step) {
    try {
      step();
    } catch (const OutOfMemoryException&) {
      throw;
    } catch (const carve::exception& e) {
      add(current + ": " + e.str());
    } catch (const std::exception& e) {
      add(current + ": " + e.what());
    }
  }

  static void receive(void* self, shared_ptr<StatusCallback::Message> m) {
    if (!m) return;
    switch (m->m_message_type) {
      case StatusCallback::MESSAGE_TYPE_PROGRESS_VALUE:
      case StatusCallback::MESSAGE_TYPE_PROGRESS_TEXT:
      case StatusCallback::MESSAGE_TYPE_GENERAL_MESSAGE:  // "Detected IFC version: IFC2X3"
      case StatusCallback::MESSAGE_TYPE_CLEAR_MESSAGES:
      case StatusCallback::MESSAGE_TYPE_CANCELED:
        return;
      default:
        break;
    }
    auto& sink = *static_cast<MessageSink*>(self);
    std::string text = utf8(m->m_message_text);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    // During an element's conversion the message is the element's, whatever item it names.
    const std::string about = m->m_entity != nullptr ? describeEntity(*m->m_entity) : std::string();
    if (!sink.current.empty()) {
      sink.add(sink.current + ": " + text + (about.empty() || about == sink.current ? "" : " (" + about + ")"));
    } else if (!about.empty()) {
      sink.add(about + ": " + text);
    } else {
      sink.add("IFC++: " + text);
    }
  }
};

// ---- the header ----------------------------------------------------------------------------

int lineOf(const std::string& text, std::size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

/// Checks that `text` is a STEP physical file and returns the FILE_SCHEMA it names, upper case.
/// Warnings for schemas read as another go to `warnings`.
std::string checkedSchema(const std::string& path, const std::string& text, std::vector<std::string>& warnings) {
  std::size_t start = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) start = 3;  // a UTF-8 byte order mark
  while (start < text.size() && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
  const std::string_view head = std::string_view(text).substr(start, 64);
  if (head.substr(0, 5) == "<?xml") throw InputError(path, "an ifcXML file; only IFC STEP files (ISO-10303-21) are read");
  if (head.substr(0, 2) == "PK") throw InputError(path, "a ZIP archive (ifcZIP?); unzip it and read the .ifc inside");
  if (head.substr(0, 13) != "ISO-10303-21;") {
    throw InputError(path, "not an IFC STEP file (it does not begin with ISO-10303-21;)");
  }
  std::size_t headerEnd = text.find("ENDSEC;", start);
  if (headerEnd == std::string::npos) headerEnd = text.size();
  const std::size_t at = text.find("FILE_SCHEMA", start);
  if (at == std::string::npos || at > headerEnd) {
    throw InputError(path, "not an IFC STEP file: its header has no FILE_SCHEMA", lineOf(text, std::min(headerEnd, text.size())));
  }
  // FILE_SCHEMA ( ( 'NAME' ...: the first quoted name after two opening brackets.
  std::size_t i = at + 11;
  const auto skipSpace = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  bool shaped = true;
  for (char expected : {'(', '(', '\''}) {
    skipSpace();
    shaped = shaped && i < text.size() && text[i] == expected;
    if (shaped) ++i;
  }
  const std::size_t close = shaped ? text.find('\'', i) : std::string::npos;
  if (close == std::string::npos || close - i > 64) {
    throw InputError(path, "cannot read FILE_SCHEMA (expected FILE_SCHEMA(('IFC...')))", lineOf(text, at));
  }
  std::string schema = text.substr(i, close - i);
  std::transform(schema.begin(), schema.end(), schema.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  const auto startsWith = [&](const char* p) { return schema.rfind(p, 0) == 0; };
  if (startsWith("IFC4X")) {
    warnings.push_back("schema " + schema + " is read as IFC4 (IFC++ 2019): its entities new since IFC4 are skipped");
  } else if (!startsWith("IFC2X3") && !startsWith("IFC4")) {
    throw InputError(path,
                     "schema '" + schema + "' is not one IFC++ reads (IFC2X3, IFC4): export the model as IFC4 or "
                     "IFC2X3 from the authoring tool, or as a mesh (OBJ, glTF, e.g. with IfcOpenShell's IfcConvert) "
                     "for `voxnav build mesh`",
                     lineOf(text, at));
  }
  return schema;
}

// ---- storeys -------------------------------------------------------------------------------

/// The storey entity that contains `object`, through spatial containment, filled openings and
/// aggregation; nullptr if none. `depth` guards against cyclic relations in a broken file.
const IfcBuildingStorey* containingStorey(const IfcObjectDefinition* object, int depth = 0) {
  if (object == nullptr || depth > 32) return nullptr;
  if (const auto* storey = dynamic_cast<const IfcBuildingStorey*>(object)) return storey;
  if (const auto* element = dynamic_cast<const ::IfcElement*>(object)) {
    for (const auto& weak : element->m_ContainedInStructure_inverse) {
      if (const auto rel = weak.lock()) {
        if (const auto* s = containingStorey(rel->m_RelatingStructure.get(), depth + 1)) return s;
      }
    }
    for (const auto& weak : element->m_FillsVoids_inverse) {  // a door in an opening of a wall
      const auto fills = weak.lock();
      if (!fills || !fills->m_RelatingOpeningElement) continue;
      if (const auto voids = fills->m_RelatingOpeningElement->m_VoidsElements_inverse.lock()) {
        if (const auto* s = containingStorey(voids->m_RelatingBuildingElement.get(), depth + 1)) return s;
      }
    }
  }
  for (const auto& weak : object->m_Decomposes_inverse) {  // a flight of a stair, a space of a storey
    if (const auto rel = weak.lock()) {
      if (const auto* s = containingStorey(rel->m_RelatingObject.get(), depth + 1)) return s;
    }
  }
  return nullptr;
}

/// World z of a product's placement origin, metres.
double placementZ(const shared_ptr<IfcProduct>& product, PlacementConverter& placements) {
  if (!product->m_ObjectPlacement) return 0.0;
  auto shape = std::make_shared<ProductShapeData>(product->m_entity_id);
  std::unordered_set<IfcObjectPlacement*> applied;
  placements.convertIfcObjectPlacement(product->m_ObjectPlacement, shape, applied, false);
  const carve::geom::vector<3> origin = shape->getTransform() * carve::geom::VECTOR(0.0, 0.0, 0.0);
  return origin.z;
}

// ---- meshes --------------------------------------------------------------------------------

/// Appends the triangles of `meshset`, transformed by `toWorld`, to `mesh`.
void appendMeshSet(const carve::mesh::MeshSet<3>& meshset, const carve::math::Matrix& toWorld, TriangleMesh& mesh) {
  if (meshset.vertex_storage.empty()) return;
  const carve::mesh::Vertex<3>* first = meshset.vertex_storage.data();
  std::vector<int> index(meshset.vertex_storage.size(), -1);
  const auto vertexIndex = [&](const carve::mesh::Vertex<3>* v) {
    const auto k = static_cast<std::size_t>(v - first);
    if (index[k] < 0) {
      const carve::geom::vector<3> p = toWorld * v->v;
      index[k] = static_cast<int>(mesh.vertices.size());
      mesh.vertices.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
    }
    return index[k];
  };
  std::vector<const carve::mesh::Vertex<3>*> loop;
  std::vector<carve::geom::vector<2>> projected;
  std::vector<carve::triangulate::tri_idx> triangles;
  for (const carve::mesh::Mesh<3>* part : meshset.meshes) {
    for (const carve::mesh::Face<3>* face : part->faces) {
      loop.clear();
      const carve::mesh::Edge<3>* e = face->edge;
      for (std::size_t i = 0; i < face->nVertices(); ++i, e = e->next) loop.push_back(e->vert);
      if (loop.size() < 3) continue;
      triangles.clear();
      if (loop.size() == 3) {
        triangles.emplace_back(0, 1, 2);
      } else {
        face->getProjectedVertices(projected);
        carve::triangulate::triangulate(projected, triangles);
      }
      const carve::geom::vector<3>& normal = face->plane.N;
      for (const auto& t : triangles) {
        const carve::mesh::Vertex<3>* a = loop[t.a];
        const carve::mesh::Vertex<3>* b = loop[t.b];
        const carve::mesh::Vertex<3>* c = loop[t.c];
        if (a == b || b == c || a == c) continue;
        if (carve::geom::dot(carve::geom::cross(b->v - a->v, c->v - a->v), normal) < 0.0) std::swap(b, c);
        const int ia = vertexIndex(a);
        const int ib = vertexIndex(b);
        const int ic = vertexIndex(c);
        mesh.triangles.emplace_back(ia, ib, ic);
      }
    }
  }
}

bool isBodyRepresentation(const RepresentationData& r) { return r.m_representation_identifier == L"Body"; }

/// Representations that may hold a body in files that do not say "Body".
bool isFallbackBodyRepresentation(const RepresentationData& r) {
  const std::wstring& id = r.m_representation_identifier;
  return id.empty() || id == L"Body-FallBack" || id == L"Facetation";
}

/// The world-frame triangles of a converted product's body; `hadBody` says whether it has a
/// body representation at all (an element with an axis or a footprint only has none).
TriangleMesh bodyMesh(ProductShapeData& shape, bool& hadBody) {
  const carve::math::Matrix toWorld = shape.getTransform();
  const bool hasBody = std::any_of(shape.m_vec_representations.begin(), shape.m_vec_representations.end(),
                                   [](const auto& r) { return r && isBodyRepresentation(*r); });
  hadBody = false;
  TriangleMesh mesh;
  for (const auto& representation : shape.m_vec_representations) {
    if (!representation) continue;
    if (hasBody ? !isBodyRepresentation(*representation) : !isFallbackBodyRepresentation(*representation)) continue;
    hadBody = true;
    for (const auto& item : representation->m_vec_item_data) {
      if (!item) continue;
      for (const auto& meshset : item->m_meshsets) {
        if (meshset) appendMeshSet(*meshset, toWorld, mesh);
      }
      for (const auto& meshset : item->m_meshsets_open) {
        if (meshset) appendMeshSet(*meshset, toWorld, mesh);
      }
    }
  }
  return mesh;
}

/// Converts one element's shape into `converter`'s shape map; failures go to `sink`.
void convertElement(GeometryConverter& converter, const shared_ptr<::IfcElement>& element, MessageSink& sink) {
  auto shape = std::make_shared<ProductShapeData>(element->m_entity_id);
  shape->m_ifc_object_definition = element;
  sink.guard([&] { converter.convertIfcProductShape(shape); });
  converter.getShapeInputData()[element->m_entity_id] = shape;
}

}  // namespace

TriangleMesh mergedMesh(const IfcModel& model, std::vector<std::uint32_t>* elementOfTriangle) {
  TriangleMesh mesh;
  if (elementOfTriangle != nullptr) elementOfTriangle->clear();
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const TriangleMesh& m = model.elements[i].mesh;
    if (elementOfTriangle != nullptr) elementOfTriangle->insert(elementOfTriangle->end(), m.triangles.size(), static_cast<std::uint32_t>(i));
    mesh.append(m);
  }
  return mesh;
}

const std::vector<std::string>& ifcBaseClasses() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& b : kBaseClasses) v.emplace_back(b.name);
    return v;
  }();
  return names;
}

IfcModel readIfc(const std::string& path, const IfcReadOptions& options) {
  IfcModel model;
  std::string text = readTextFile(path, "the IFC file");
  model.schema = checkedSchema(path, text, model.warnings);

  // carve's epsilon is a process global, and IFC++'s converters share caches: one read at a time.
  static std::mutex ifcppMutex;
  const std::lock_guard<std::mutex> lock(ifcppMutex);

  MessageSink sink;
  auto building = std::make_shared<BuildingModel>();
  building->setMessageCallBack(&sink, &MessageSink::receive);
  ReaderSTEP reader;
  reader.setMessageCallBack(&sink, &MessageSink::receive);
  try {
    // loadModelFromFile would convert the path through setlocale("en_US.UTF-8"), which fails where
    // that locale is not installed, and then reads nothing: the text is handed over instead.
    reader.loadModelFromString(text, building);
  } catch (const OutOfMemoryException&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, std::string("IFC++ cannot read it: ") + e.what());
  }
  text.clear();
  text.shrink_to_fit();
  const auto& entities = building->getMapIfcEntities();
  if (entities.empty()) {
    std::string why = sink.messages.empty() ? std::string() : " (" + sink.messages.front() + ")";
    throw InputError(path, "holds no IFC entity IFC++ can read" + why +
                               "; an IFC file is ISO 10303-21 text (ISO-10303-21; HEADER; ... DATA; ...) of schema "
                               "IFC2X3 or IFC4: re-export it, or export a mesh (OBJ, glTF) for `voxnav build mesh`");
  }
  const double lengthFactor = building->getUnitConverter()->getLengthInMeterFactor();
  model.lengthUnitInMetres = lengthFactor;

  GeometryConverter converter(building);  // redirects the model's messages to itself
  converter.setMessageCallBack(&sink, &MessageSink::receive);
  converter.getGeomSettings()->setRenderBoundingBoxes(false);
  PlacementConverter& placements = *converter.getRepresentationConverter()->getPlacementConverter();

  // Storeys, sorted by elevation; and every product counted by class.
  struct StoreyEntry {
    IfcStorey storey;
    int entityId;
  };
  std::vector<StoreyEntry> storeys;
  for (const auto& [id, entity] : entities) {
    const auto product = dynamic_pointer_cast<IfcProduct>(entity);
    if (!product) continue;
    ++model.classCounts[product->className()];
    if (const auto storey = dynamic_pointer_cast<IfcBuildingStorey>(product)) {
      IfcStorey s;
      s.name = nameOf(*storey);
      s.globalId = globalIdOf(*storey);
      s.elevation = storey->m_Elevation ? storey->m_Elevation->m_value * lengthFactor : placementZ(product, placements);
      storeys.push_back({s, id});
    }
  }
  std::stable_sort(storeys.begin(), storeys.end(), [](const StoreyEntry& a, const StoreyEntry& b) {
    if (a.storey.elevation != b.storey.elevation) return a.storey.elevation < b.storey.elevation;
    return a.storey.name < b.storey.name;
  });
  std::map<int, int> storeyIndex;
  for (std::size_t i = 0; i < storeys.size(); ++i) {
    storeyIndex[storeys[i].entityId] = static_cast<int>(i);
    model.storeys.push_back(storeys[i].storey);
  }
  if (!options.geometry) {
    model.warnings.insert(model.warnings.end(), sink.messages.begin(), sink.messages.end());
    return model;
  }

  // The selected elements' shapes, in entity-id order (the map's).
  carve::setEpsilon(1.5e-05 * lengthFactor);  // as GeometryConverter::convertGeometry sets it
  std::size_t candidates = 0;
  std::size_t selected = 0;
  std::vector<shared_ptr<::IfcElement>> elements;
  for (const auto& [id, entity] : entities) {
    const auto element = dynamic_pointer_cast<::IfcElement>(entity);
    if (!element || dynamic_pointer_cast<IfcFeatureElementSubtraction>(element)) continue;  // openings: never
    if (!element->m_Representation) continue;
    ++candidates;
    if (options.mesh && !options.mesh(baseClassOf(*element), element->className())) continue;
    ++selected;
    sink.current = describeEntity(*element);
    convertElement(converter, element, sink);
    elements.push_back(element);
  }
  for (auto& [id, shape] : converter.getShapeInputData()) {  // openings of a wall cut from its aggregated parts too
    const auto definition = shape->m_ifc_object_definition.lock();
    if (!definition) continue;
    sink.current = describeEntity(*definition);
    sink.guard([&] { converter.subtractOpeningsInRelatedObjects(shape); });
  }
  sink.current.clear();

  for (const auto& element : elements) {
    auto& shape = converter.getShapeInputData()[element->m_entity_id];
    io::IfcElement out;
    bool hadBody = false;
    out.mesh = bodyMesh(*shape, hadBody);
    if (out.mesh.empty()) {
      if (hadBody) {
        const std::string who = describeEntity(*element);
        const bool reported = std::any_of(sink.messages.begin(), sink.messages.end(),
                                          [&](const std::string& m) { return m.rfind(who + ":", 0) == 0; });
        if (!reported) sink.add(who + ": its Body representation gave no triangle");
      }
      continue;
    }
    out.ifcClass = element->className();
    out.baseClass = baseClassOf(*element);
    out.name = nameOf(*element);
    out.globalId = globalIdOf(*element);
    out.entityId = static_cast<std::size_t>(element->m_entity_id);
    if (const auto* storey = containingStorey(element.get())) out.storey = storeyIndex.at(storey->m_entity_id);
    model.elements.push_back(std::move(out));
  }
  model.warnings.insert(model.warnings.end(), sink.messages.begin(), sink.messages.end());

  if (model.elements.empty()) {
    if (candidates == 0) throw InputError(path, "holds no geometry (no element has a shape representation)");
    if (selected == 0) {
      throw InputError(path, "holds no geometry among the elements asked for (none of its " +
                                 std::to_string(candidates) + " elements with a shape was selected)");
    }
    std::string why = sink.messages.empty() ? std::string() : "; first problem: " + sink.messages.front();
    throw InputError(path, "holds no geometry (none of the " + std::to_string(selected) +
                               " elements asked for gave a triangle" + why + ")");
  }
  return model;
}

}  // namespace voxnav::io
