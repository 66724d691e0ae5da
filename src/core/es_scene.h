/* es_scene: the paper's three configurations of a cell pair, the one table
 * the parameters (--scene), the distance sweep and the trade-off study use.
 *   A: both cells perpendicular to the line of centres, d = 2 l;
 *   B: both along it (collinear), d = 2.5 l;
 *   C: cell 1 perpendicular, cell 2 along it, d = 2 l. */
#ifndef ES_SCENE_H
#define ES_SCENE_H

#define ES_SCENE_COUNT 3

typedef struct {
  char name;              /* 'A', 'B', 'C' */
  double theta1, theta2;  /* orientations [rad] */
  double d_over_l;        /* centre distance in cell lengths */
} es_scene;

/* Scene by index 0..ES_SCENE_COUNT-1 (A, B, C); NULL outside. */
const es_scene *es_scene_get(int index);
/* Scene by name ('A', 'B', 'C'); NULL if there is none. */
const es_scene *es_scene_find(char name);

#endif
