#!/usr/bin/env bash
# Regenerates the golden images that render_golden_test compares against. Run it only after
# looking at what changed (the images are small PNGs: open them), and commit them with the reason.
set -euo pipefail
cd "$(dirname "$0")/../.."
# The slrender to run: build/bin/slrender unless SLRENDER names another (a worktree's build dir).
slrender=${SLRENDER:-build/bin/slrender}
maps=tests/render/golden/maps
for object in plane sphere; do
    for shader in brick plastic matte metal constant defaultsurface; do
        "$slrender" "$shader" --object "$object" --res 64 64 --spp 4 -o "tests/render/golden/${shader}_${object}.png"
    done
    "$slrender" paintedplastic --object "$object" --res 64 64 --spp 4 --param "texturename=\"$maps/checker.png\"" \
        -o "tests/render/golden/paintedplastic_${object}.png"
    "$slrender" shinymetal --object "$object" --res 64 64 --spp 4 --param "texturename=\"$maps/sky.exr\"" \
        -o "tests/render/golden/shinymetal_${object}.png"
done
# matte under each standard light alone (world space: the sphere at the origin, the camera at z = -4.7)
"$slrender" matte --res 64 64 --spp 4 --light ambientlight:intensity=0.5 -o tests/render/golden/matte_ambientlight.png
"$slrender" matte --res 64 64 --spp 4 --light distantlight:from=1,1,-1,to=0,0,0 -o tests/render/golden/matte_distantlight.png
"$slrender" matte --res 64 64 --spp 4 --light pointlight:from=-1.5,1.5,-2.5,intensity=8 -o tests/render/golden/matte_pointlight.png
"$slrender" matte --res 64 64 --spp 4 --light spotlight:from=0,2,-3,to=0,0,0,intensity=12,coneangle=0.3 \
    -o tests/render/golden/matte_spotlight.png
# displacement, the skybox and the sphere's parametrisations (docs/mapping.md)
for object in plane sphere; do
    "$slrender" brick --displacement brickbump --object "$object" --res 64 64 --spp 4 \
        -o "tests/render/golden/brickbump_${object}.png"
done
for projection in planar spherical cylindrical; do
    "$slrender" projected --param "projection=\"$projection\"" --camera 1.2 2 -3.9 --res 64 64 --spp 4 \
        -o "tests/render/golden/projected_${projection}.png"
done
"$slrender" shinymetal --environment "$maps/sky.exr" --param "texturename=\"$maps/sky.exr\"" --camera 0 0.8 -4.7 \
    --res 64 64 --spp 4 -o tests/render/golden/skybox_shinymetal.png
"$slrender" shinymetal --displacement shaders/classic/bumpy.sl:Km=0.03 --environment "$maps/sky.exr" \
    --param "texturename=\"$maps/sky.exr\"" --camera 0 0.8 -4.7 --res 64 64 --spp 4 -o tests/render/golden/skybox_bumpy.png
# shadowspot on the sphere and the ground, by a ray and by a shadow map from the light
shadow_view=(--object sphere+plane --camera 0 2.5 -6 --look-at 0 -0.4 0 --fov 40 --res 64 64 --spp 4
             --light ambientlight:intensity=0.1)
spot=shadowspot:from=2.5,5,-1.5,to=0,-1,0,intensity=35,coneangle=0.7
"$slrender" matte "${shadow_view[@]}" --light "$spot,shadowname=raytrace" -o tests/render/golden/shadowspot_raytrace.png
map=$(mktemp -d)/spot.tex
"$slrender" --object sphere+plane --shadowmap from=2.5,5,-1.5,to=0,-1,0,coneangle=0.7 --res 256 256 -o "$map"
"$slrender" matte "${shadow_view[@]}" --light "$spot,shadowname=$map,blur=0.01" -o tests/render/golden/shadowspot_map.png
rm -r "$(dirname "$map")"
