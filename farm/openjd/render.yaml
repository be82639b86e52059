# Open Job Description template (what AWS Deadline Cloud runs): one image rendered as
# Tiles bands on as many workers, then assembled once every tile succeeded.
#   openjd run farm/openjd/render.yaml --step Assemble --run-dependencies \
#     -p SceneFile=$PWD/scenes/granite.json -p OutputDir=$PWD/out -p Tiles=4 -p RenderArgs="--spp 64"
# Each task re-uses a complete part (--skip-existing), so a retried job repeats no work.
specificationVersion: jobtemplate-2023-09
name: "gabortrace tiles: {{RawParam.SceneFile}}"
description: Render a gabortrace scene in Tiles bands of rows, then assemble them (docs/FARM.md).
parameterDefinitions:
- name: SceneFile
  type: PATH
  objectType: FILE
  dataFlow: IN
  description: The scene (.json, .gltf/.glb or a mesh file).
- name: OutputDir
  type: PATH
  objectType: DIRECTORY
  dataFlow: OUT
  description: Where the parts and the assembled image go.
- name: Tiles
  type: INT
  default: 4
  minValue: 1
  maxValue: 4096
  description: Number of tiles (one task each).
- name: Name
  type: STRING
  default: image
  description: The assembled image is OutputDir/Name.exr (+ .png).
- name: RenderArgs
  type: STRING
  default: ""
  description: More `gabortrace render` flags, the same for every tile (e.g. --spp 256).
- name: Threads
  type: INT
  default: 0
  minValue: 0
  description: Threads per task; 0 for all of the worker's cores.
- name: Gabortrace
  type: STRING
  default: gabortrace
  description: The gabortrace binary as the workers see it.
steps:
- name: RenderTiles
  parameterSpace:
    taskParameterDefinitions:
    - name: Tile
      type: INT
      range: "1-{{Param.Tiles}}"
  script:
    actions:
      onRun:
        command: bash
        args: ["{{Task.File.Render}}"]
    embeddedFiles:
    - name: Render
      type: TEXT
      data: |
        set -euo pipefail
        i=$(( {{Task.Param.Tile}} - 1 ))  # --tile counts from 0
        threads=()
        [ "{{Param.Threads}}" -gt 0 ] && threads=(--threads "{{Param.Threads}}")
        mkdir -p "{{Param.OutputDir}}"
        # JSON progress lines are passed on and turned into OpenJD's progress updates.
        "{{Param.Gabortrace}}" render "{{Param.SceneFile}}" {{Param.RenderArgs}} --tile "$i/{{Param.Tiles}}" \
          "${threads[@]}" --skip-existing --progress json \
          -o "{{Param.OutputDir}}/part_$(printf %04d "$i").exr" |
        while IFS= read -r line; do
          echo "$line"
          case "$line" in
            *'"event":"progress"'*)
              f=${line#*\"fraction\":}
              echo "openjd_progress: $(awk -v f="${f%%,*}" 'BEGIN { printf "%.1f", 100 * f }')" ;;
          esac
        done
- name: Assemble
  dependencies:
  - dependsOn: RenderTiles
  script:
    actions:
      onRun:
        command: bash
        args: ["{{Task.File.Assemble}}"]
    embeddedFiles:
    - name: Assemble
      type: TEXT
      data: |
        set -euo pipefail
        parts=()
        for ((i = 0; i < {{Param.Tiles}}; ++i)); do parts+=("{{Param.OutputDir}}/part_$(printf %04d "$i").exr"); done
        "{{Param.Gabortrace}}" assemble "${parts[@]}" -o "{{Param.OutputDir}}/{{Param.Name}}.exr"
