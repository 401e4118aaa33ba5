#!/usr/bin/env bash
# Renders the pictures of docs/mapping.md into docs/images/mapping/: the three sphere
# parametrisations with a checker and with a labelled texture, the bump-mapped brick, and
# shinymetal reflecting a skybox. The maps are made here with oiiotool (nothing downloaded).
# Usage: bash docs/make_mapping_images.sh   (after building; needs oiiotool, from openimageio-tools, and fonts-dejavu-core)
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
dest=docs/images/mapping
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
render=build/bin/slrender
label() { oiiotool "$1" --colorconvert linear sRGB --text:x=8:y=20:size=16:color=${4:-1,1,1}:font=$font "$2" -d uint8 -o "$3"; }

# A sky for the skybox: a blue gradient above the horizon, a checkered ground below (lat-long 2:1).
oiiotool --pattern fill:top=0.1,0.3,0.85:bottom=0.85,0.9,1.0 1024x256 3 -o "$out/top.exr"
oiiotool --pattern checker:width=32:height=32:color1=0.15,0.12,0.1:color2=0.7,0.6,0.45 1024x256 3 -o "$out/ground.exr"
oiiotool "$out/top.exr" "$out/ground.exr" --mosaic 1x2 -o "$out/sky.exr"
# A texture whose orientation reads at a glance: a coloured grid with its quadrants named.
oiiotool --pattern checker:width=64:height=64:color1=0.9,0.85,0.7:color2=0.25,0.4,0.7 512x512 3 \
    --text:x=60:y=140:size=64:color=0.7,0.1,0.1:font=$font "s0 t0" \
    --text:x=316:y=140:size=64:color=0.7,0.1,0.1:font=$font "s1 t0" \
    --text:x=60:y=400:size=64:color=0.7,0.1,0.1:font=$font "s0 t1" \
    --text:x=316:y=400:size=64:color=0.7,0.1,0.1:font=$font "s1 t1" -o "$out/grid.png"

tiles=()
for proj in planar spherical cylindrical; do
    for what in checker texture; do
        extra=()
        [ "$what" = texture ] && extra=(--param "texturename=\"$out/grid.png\"")
        # From above the equator, so a pole and the seam are in view.
        "$render" projected --param "projection=\"$proj\"" "${extra[@]}" --camera 2 2.4 -3.4 --res 256 256 --spp 4 \
            -o "$out/$proj-$what.exr" > /dev/null
        label "$out/$proj-$what.exr" "$proj ($what)" "$out/$proj-$what.png"
        tiles+=("$out/$proj-$what.png")
    done
done
oiiotool "${tiles[0]}" "${tiles[2]}" "${tiles[4]}" "${tiles[1]}" "${tiles[3]}" "${tiles[5]}" --mosaic 3x2 -o "$dest/projections.png"

lights=(--light "distantlight:from=-3,1,-1,to=0,0,0" --light ambientlight:intensity=0.2)
for ob in sphere plane; do
    "$render" brick --object "$ob" "${lights[@]}" --res 256 256 --spp 4 -o "$out/brick-$ob.exr" > /dev/null
    "$render" brick --displacement brickbump --object "$ob" "${lights[@]}" --res 256 256 --spp 4 -o "$out/bump-$ob.exr" > /dev/null
    label "$out/brick-$ob.exr" "brick ($ob)" "$out/brick-$ob.png"
    label "$out/bump-$ob.exr" "brick + brickbump ($ob)" "$out/bump-$ob.png"
done
oiiotool "$out/brick-sphere.png" "$out/bump-sphere.png" "$out/brick-plane.png" "$out/bump-plane.png" --mosaic 4x1 -o "$dest/brickbump.png"

"$render" shinymetal --environment "$out/sky.exr" --param "texturename=\"$out/sky.exr\"" --param Kr=0.9 \
    --camera 0 0.8 -4.7 --res 384 384 --spp 4 -o "$out/shiny.exr" > /dev/null
"$render" shinymetal --displacement shaders/classic/bumpy.sl:Km=0.03 -I shaders/classic --environment "$out/sky.exr" \
    --param "texturename=\"$out/sky.exr\"" --param Kr=0.9 --camera 0 0.8 -4.7 --res 384 384 --spp 4 -o "$out/bumpy.exr" > /dev/null
label "$out/shiny.exr" "shinymetal, --environment sky" "$out/shiny.png" 0.1,0.1,0.2
label "$out/bumpy.exr" "shinymetal + bumpy, --environment sky" "$out/bumpy.png" 0.1,0.1,0.2
oiiotool "$out/shiny.png" "$out/bumpy.png" --mosaic 2x1 -o "$dest/skybox.png"
echo "wrote $dest/projections.png, brickbump.png and skybox.png"
