#include "es_scene.h"

#include <math.h>

static const es_scene scenes[ES_SCENE_COUNT] = {
    {'A', M_PI / 2, M_PI / 2, 2.0}, {'B', 0.0, 0.0, 2.5}, {'C', M_PI / 2, 0.0, 2.0}};

const es_scene *es_scene_get(int index) {
  return index >= 0 && index < ES_SCENE_COUNT ? &scenes[index] : 0;
}

const es_scene *es_scene_find(char name) {
  for (int i = 0; i < ES_SCENE_COUNT; i++)
    if (scenes[i].name == name) return &scenes[i];
  return 0;
}
