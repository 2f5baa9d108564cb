# gltf-material.jq -- a JSON-schema-style check of the glTF 2.0 parts a
# material file uses (glTF 2.0 specification: asset, material,
# material.pbrMetallicRoughness; KHR_materials_specular, KHR_materials_ior),
# written from the specification, not from gonio's writer.  Prints one
# line per violation; no output means the file conforms.
def num_in($lo; $hi): type == "number" and . >= $lo and . <= $hi;
def only($allowed): [keys[] | select(. as $k | $allowed | any(.[]; . == $k) | not)];
def check(cond; msg): if cond then empty else msg end;

(check(type == "object"; "root: not an object")),
(check(has("asset"); "asset: required")),
(.asset | check(type == "object" and (.version | type) == "string" and
	(.version | test("^[0-9]+\\.[0-9]+$")); "asset.version: a string \"major.minor\" required")),
(.asset | check(.version == "2.0"; "asset.version: not 2.0")),
(.asset | check((.generator // "") | type == "string"; "asset.generator: not a string")),
(check((.extensionsUsed // []) | type == "array" and all(.[]; type == "string")
	and (length == (unique | length)); "extensionsUsed: an array of unique strings")),
(check((.materials | type) == "array" and (.materials | length) >= 1;
	"materials: a non-empty array required")),
(. as $root | .materials[]? |
	(check(type == "object"; "material: not an object")),
	(only(["name", "extensions", "extras", "pbrMetallicRoughness",
		"normalTexture", "occlusionTexture", "emissiveTexture",
		"emissiveFactor", "alphaMode", "alphaCutoff", "doubleSided"]) |
		.[] | "material: unknown property \(.)"),
	(check((.name // "") | type == "string"; "material.name: not a string")),
	(check((.alphaMode // "OPAQUE") | IN("OPAQUE", "MASK", "BLEND");
		"material.alphaMode: not OPAQUE, MASK or BLEND")),
	(check((.emissiveFactor // [0, 0, 0]) | type == "array" and length == 3 and
		all(.[]; num_in(0; 1)); "material.emissiveFactor: 3 numbers in [0, 1]")),
	(.pbrMetallicRoughness // {} |
		(only(["baseColorFactor", "baseColorTexture", "metallicFactor",
			"roughnessFactor", "metallicRoughnessTexture", "extensions",
			"extras"]) | .[] | "pbrMetallicRoughness: unknown property \(.)"),
		(check((.baseColorFactor // [1, 1, 1, 1]) | type == "array" and
			length == 4 and all(.[]; num_in(0; 1));
			"baseColorFactor: 4 numbers in [0, 1]")),
		(check((.metallicFactor // 1) | num_in(0; 1); "metallicFactor: a number in [0, 1]")),
		(check((.roughnessFactor // 1) | num_in(0; 1); "roughnessFactor: a number in [0, 1]"))),
	(.extensions // {} |
		(keys[] as $k | $root | check((.extensionsUsed // []) | index($k);
			"extension \($k): not in extensionsUsed"))),
	(.extensions.KHR_materials_specular // null | select(. != null) |
		(only(["specularFactor", "specularTexture", "specularColorFactor",
			"specularColorTexture", "extensions", "extras"]) | .[] |
			"KHR_materials_specular: unknown property \(.)"),
		(check((.specularFactor // 1) | num_in(0; 1); "specularFactor: a number in [0, 1]")),
		(check((.specularColorFactor // [1, 1, 1]) | type == "array" and
			length == 3 and all(.[]; type == "number" and . >= 0);
			"specularColorFactor: 3 numbers >= 0"))),
	(.extensions.KHR_materials_ior // null | select(. != null) |
		(only(["ior", "extensions", "extras"]) | .[] |
			"KHR_materials_ior: unknown property \(.)"),
		(check((.ior // 1.5) | type == "number" and (. == 0 or . >= 1);
			"ior: 0 or a number >= 1")))
)
